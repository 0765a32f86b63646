"""The compiled core of :func:`agvpaper.planning.astar.astar` (numba, nopython mode).

This is the only implementation of the search: the public function validates the query,
calls :func:`search`, and turns its arrays into a :class:`~agvpaper.planning.astar.PlanResult`. The
open table is a binary heap kept in flat arrays (lazy deletion: an entry whose node has since
been closed, or reached more cheaply, is skipped when popped). Setting the environment
variable ``NUMBA_DISABLE_JIT=1`` runs the very same code as plain Python.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

# heuristic codes
H_EUCLIDEAN, H_OCTILE, H_MANHATTAN, H_ZERO = 0, 1, 2, 3
# tie-break codes
T_FIFO, T_LIFO, T_MIN_H = 0, 1, 2
# trace event codes
EV_CLOSE, EV_OPEN, EV_UPDATE, EV_REOPEN = 0, 1, 2, 3

# Equal-cost comparisons: a path cost or an F value is treated as equal to another within this.
EPS = 1e-9
QUANT = 1e9  # heap keys are F rounded to 1e-9 so that exactly equal costs tie exactly

SQRT2 = math.sqrt(2.0)


@njit(cache=True, inline="always")
def _h(code, x, y, gx, gy):
    dx = abs(x - gx)
    dy = abs(y - gy)
    if code == 0:
        return math.sqrt(dx * dx + dy * dy)
    if code == 1:
        lo = min(dx, dy)
        hi = max(dx, dy)
        return (hi - lo) + SQRT2 * lo
    if code == 2:
        return float(dx + dy)
    return 0.0


@njit(cache=True, inline="always")
def _less(kf, kt, kc, i, j):
    if kf[i] != kf[j]:
        return kf[i] < kf[j]
    if kt[i] != kt[j]:
        return kt[i] < kt[j]
    return kc[i] < kc[j]


@njit(cache=True)
def _swap(kf, kt, kc, hn, hg, i, j):
    kf[i], kf[j] = kf[j], kf[i]
    kt[i], kt[j] = kt[j], kt[i]
    kc[i], kc[j] = kc[j], kc[i]
    hn[i], hn[j] = hn[j], hn[i]
    hg[i], hg[j] = hg[j], hg[i]


@njit(cache=True)
def search(blocked, start, goal, ddx, ddy, corner_cutting, hcode, tcode, trace_cap):
    """Run A* on ``blocked`` (bool, shape (H, W), indexed [y, x]); cells are flat ids y*W + x.

    ``ddx, ddy`` (int64 arrays) are the children's moves in generation order; a move with both
    components non-zero is a diagonal (cost sqrt 2, subject to the corner rule).

    Returns ``(found, parent, g, expanded, pushes, reopened, ev_kind, ev_node, ev_parent,
    ev_g, ev_f, n_events)``. ``parent[v] = -1`` for the start and unreached cells.
    """
    H, W = blocked.shape
    n = H * W
    g = np.full(n, np.inf)
    parent = np.full(n, -1, dtype=np.int64)
    closed = np.zeros(n, dtype=np.bool_)

    ndir = ddx.shape[0]
    diag = np.zeros(ndir, dtype=np.bool_)
    dcost = np.ones(ndir)
    for k in range(ndir):
        if ddx[k] != 0 and ddy[k] != 0:
            diag[k] = True
            dcost[k] = SQRT2

    cap = 1024
    kf = np.empty(cap, dtype=np.int64)
    kt = np.empty(cap, dtype=np.int64)
    kc = np.empty(cap, dtype=np.int64)
    hn = np.empty(cap, dtype=np.int64)
    hg = np.empty(cap, dtype=np.float64)
    size = 0
    counter = 0

    ev_kind = np.empty(trace_cap, dtype=np.int8)
    ev_node = np.empty(trace_cap, dtype=np.int64)
    ev_parent = np.empty(trace_cap, dtype=np.int64)
    ev_g = np.empty(trace_cap, dtype=np.float64)
    ev_f = np.empty(trace_cap, dtype=np.float64)
    n_ev = 0

    sx, sy = start
    gx, gy = goal
    s = sy * W + sx
    t = gy * W + gx
    g[s] = 0.0
    h0 = _h(hcode, sx, sy, gx, gy)
    # push start
    kf[0] = np.int64(round(h0 * QUANT))
    kt[0] = np.int64(round(h0 * QUANT)) if tcode == 2 else 0
    kc[0] = 0
    hn[0] = s
    hg[0] = 0.0
    size = 1
    counter = 1
    pushes = 1
    if n_ev < trace_cap:
        ev_kind[n_ev] = 1
        ev_node[n_ev] = s
        ev_parent[n_ev] = -1
        ev_g[n_ev] = 0.0
        ev_f[n_ev] = h0
        n_ev += 1

    expanded = 0
    reopened = 0
    found = False
    while size > 0:
        # pop min
        u = hn[0]
        gu_entry = hg[0]
        size -= 1
        if size > 0:
            kf[0] = kf[size]
            kt[0] = kt[size]
            kc[0] = kc[size]
            hn[0] = hn[size]
            hg[0] = hg[size]
            i = 0
            while True:
                l = 2 * i + 1
                if l >= size:
                    break
                m = l
                r = l + 1
                if r < size and _less(kf, kt, kc, r, l):
                    m = r
                if _less(kf, kt, kc, m, i):
                    _swap(kf, kt, kc, hn, hg, m, i)
                    i = m
                else:
                    break
        if closed[u] or gu_entry > g[u] + EPS:
            continue  # stale entry
        closed[u] = True
        expanded += 1
        ux = u % W
        uy = u // W
        if n_ev < trace_cap:
            ev_kind[n_ev] = 0
            ev_node[n_ev] = u
            ev_parent[n_ev] = parent[u]
            ev_g[n_ev] = g[u]
            ev_f[n_ev] = g[u] + _h(hcode, ux, uy, gx, gy)
            n_ev += 1
        if u == t:
            found = True
            break
        gu = g[u]
        for k in range(ndir):
            vx = ux + ddx[k]
            vy = uy + ddy[k]
            if vx < 0 or vy < 0 or vx >= W or vy >= H:
                continue
            if blocked[vy, vx]:
                continue
            if diag[k] and not corner_cutting:
                if blocked[uy, vx] or blocked[vy, ux]:
                    continue
            v = vy * W + vx
            ng = gu + dcost[k]
            if ng >= g[v] - EPS:
                continue
            kind = 1
            if closed[v]:
                # Fig. 3: a closed node reached more cheaply is restored to the open table
                closed[v] = False
                reopened += 1
                kind = 3
            elif g[v] < np.inf:
                kind = 2
            g[v] = ng
            parent[v] = u
            hv = _h(hcode, vx, vy, gx, gy)
            fv = ng + hv
            if size == cap:
                cap2 = cap * 2
                kf2 = np.empty(cap2, dtype=np.int64)
                kt2 = np.empty(cap2, dtype=np.int64)
                kc2 = np.empty(cap2, dtype=np.int64)
                hn2 = np.empty(cap2, dtype=np.int64)
                hg2 = np.empty(cap2, dtype=np.float64)
                kf2[:size] = kf[:size]
                kt2[:size] = kt[:size]
                kc2[:size] = kc[:size]
                hn2[:size] = hn[:size]
                hg2[:size] = hg[:size]
                kf, kt, kc, hn, hg = kf2, kt2, kc2, hn2, hg2
                cap = cap2
            j = size
            kf[j] = np.int64(round(fv * QUANT))
            kt[j] = np.int64(round(hv * QUANT)) if tcode == 2 else 0
            kc[j] = -counter if tcode == 1 else counter
            hn[j] = v
            hg[j] = ng
            counter += 1
            size += 1
            pushes += 1
            while j > 0:
                p = (j - 1) // 2
                if _less(kf, kt, kc, j, p):
                    _swap(kf, kt, kc, hn, hg, j, p)
                    j = p
                else:
                    break
            if n_ev < trace_cap:
                ev_kind[n_ev] = kind
                ev_node[n_ev] = v
                ev_parent[n_ev] = u
                ev_g[n_ev] = ng
                ev_f[n_ev] = fv
                n_ev += 1
    return found, parent, g, expanded, pushes, reopened, ev_kind, ev_node, ev_parent, ev_g, ev_f, n_ev
