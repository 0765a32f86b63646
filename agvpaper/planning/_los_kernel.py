"""The compiled line-of-sight test between cell centres (numba), used by
:func:`agvpaper.planning.geometry.line_of_sight` and the key-point loop.

Doubled integer coordinates: the centre of cell ``(x, y)`` is ``(2x + 1, 2y + 1)`` and its
square is ``[2x, 2x + 2] x [2y, 2y + 2]``, so every cross product is an exact integer. The
per-cell tests are those of :mod:`agvpaper.planning.geometry` (``"paper"``: Eqs. 12-15;
``"safe"``: closed supercover); :func:`_segment_blocked` applies them to the cells along the
segment only.
"""

from __future__ import annotations

from ._jit import jit


@jit(inline="always")
def _cr(ox, oy, ax, ay, bx, by):
    return (ax - ox) * (by - oy) - (ay - oy) * (bx - ox)


@jit(inline="always")
def _opp(u, v):
    return (u > 0 and v < 0) or (u < 0 and v > 0)


@jit
def _hits_paper(X0, Y0, X1, Y1, x0, y0):
    """Doubled coordinates: segment (X0, Y0)-(X1, Y1) vs cell square [x0, x0+2] x [y0, y0+2]."""
    x1 = x0 + 2
    y1 = y0 + 2
    # diagonal N=(x0, y0) -> Q=(x1, y1)
    if _opp(_cr(X0, Y0, X1, Y1, x1, y1), _cr(X0, Y0, X1, Y1, x0, y0)) and _opp(
        _cr(x0, y0, x1, y1, X0, Y0), _cr(x0, y0, x1, y1, X1, Y1)
    ):
        return True
    # diagonal P=(x0, y1) -> M=(x1, y0)
    if _opp(_cr(X0, Y0, X1, Y1, x1, y0), _cr(X0, Y0, X1, Y1, x0, y1)) and _opp(
        _cr(x0, y1, x1, y0, X0, Y0), _cr(x0, y1, x1, y0, X1, Y1)
    ):
        return True
    return False


@jit
def _hits_safe(X0, Y0, X1, Y1, x0, y0):
    """Doubled coordinates; the caller guarantees the extents overlap (closed)."""
    x1 = x0 + 2
    y1 = y0 + 2
    s0 = _cr(X0, Y0, X1, Y1, x0, y0)
    s1 = _cr(X0, Y0, X1, Y1, x1, y0)
    s2 = _cr(X0, Y0, X1, Y1, x1, y1)
    s3 = _cr(X0, Y0, X1, Y1, x0, y1)
    if s0 > 0 and s1 > 0 and s2 > 0 and s3 > 0:
        return False
    if s0 < 0 and s1 < 0 and s2 < 0 and s3 < 0:
        return False
    return True


@jit
def _segment_blocked(blocked, ax, ay, cx, cy, mode):
    """True if the segment between the centres of cells (ax, ay) and (cx, cy) meets an obstacle.

    mode 0 = paper (Eqs. 12-15), 1 = safe (closed supercover). Walks the segment's supercover
    (the cells whose closed square meets the closed segment) column by column, exactly, in
    doubled integer coordinates: ``O(max(|dx|, |dy|))`` cells, stopping at the first hit.
    """
    H, W = blocked.shape
    X0 = 2 * ax + 1
    Y0 = 2 * ay + 1
    X1 = 2 * cx + 1
    Y1 = 2 * cy + 1
    # walk left to right: (lx, ly) -> (rx, ry) in doubled coordinates
    if X0 <= X1:
        lX, lY, rX, rY = X0, Y0, X1, Y1
    else:
        lX, lY, rX, rY = X1, Y1, X0, Y0
    dX = rX - lX
    dY = rY - lY
    ylo_all = max(min(ay, cy), 0)
    yhi_all = min(max(ay, cy), H - 1)
    for ox in range(max((lX - 1) // 2, 0), min((rX - 1) // 2, W - 1) + 1):
        if dX == 0:
            ylo = ylo_all
            yhi = yhi_all
        else:
            xl = max(2 * ox, lX)
            xr = min(2 * ox + 2, rX)
            nl = lY * dX + (xl - lX) * dY  # Y(xl) * dX
            nr = lY * dX + (xr - lX) * dY
            lo = min(nl, nr)
            hi = max(nl, nr)
            # rows whose closed extent [2y, 2y + 2] meets [lo, hi] / dX
            ylo = max(-((-lo) // (2 * dX)) - 1, ylo_all)
            yhi = min(hi // (2 * dX), yhi_all)
        for oy in range(ylo, yhi + 1):
            if blocked[oy, ox]:
                if mode == 0:
                    if _hits_paper(X0, Y0, X1, Y1, 2 * ox, 2 * oy):
                        return True
                else:
                    if _hits_safe(X0, Y0, X1, Y1, 2 * ox, 2 * oy):
                        return True
    return False
