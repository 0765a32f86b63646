"""What any map can give: :func:`segment_multisets` enumerates the ways a key-point path of ``k``
segments between cell centres can reach a reported length (each segment an integer vector
``(a, b)`` of length ``sqrt(a^2 + b^2)``, the vectors adding up to the query's displacement);
:func:`min_length_bound` is the bound that an ``n``-node grid path is at least ``n - 1`` long."""

from __future__ import annotations

import math
from typing import Sequence

from ...errors import InvalidQueryError

__all__ = ['min_length_bound', 'segment_multisets']


# ------------------------------------------------------------------------------------------------
# bounds
# ------------------------------------------------------------------------------------------------


def min_length_bound(nodes: int) -> int:
    """Least length of a grid path with ``nodes`` cells: every move is 1 or sqrt(2) long.

    >>> min_length_bound(50) > 29.000     # Table 2's 50 nodes cannot go with 29.000
    True
    """
    if nodes < 1:
        raise InvalidQueryError(f"a path has at least one node, got {nodes}")
    return nodes - 1


def segment_multisets(displacement: Sequence[int], length: float, n_segments: int, *, tol: float = 0.0005,
                      monotone: bool = True, radius: int = 20) -> list[tuple[tuple[tuple[int, int], ...], float]]:
    """All multisets of ``n_segments`` integer vectors that add up to ``displacement`` and whose
    Euclidean lengths add up to ``length`` within ``tol`` (the rounding of a 3-decimal number).

    A key-point path between cell centres is such a sum; an empty answer proves that no
    key-point path with that many segments has that length. ``monotone=True`` keeps only
    vectors pointing the way of the displacement in x and in y (the key points of a monotone
    A* path); otherwise components run over ``-radius..radius``.

    Returns a sorted list of ``(vectors, total_length)``, vectors sorted.

    Examples
    --------
    >>> segment_multisets((3, 4), 5.0, 1)
    [(((3, 4),), 5.0)]
    >>> segment_multisets((3, 4), 7.0, 2)
    [(((0, 4), (3, 0)), 7.0)]
    >>> segment_multisets((3, 4), 6.0, 2)
    []
    """
    dx, dy = (int(v) for v in displacement)
    if n_segments < 1:
        raise InvalidQueryError(f"n_segments must be >= 1, got {n_segments}")
    if monotone:
        sx = 1 if dx >= 0 else -1
        sy = 1 if dy >= 0 else -1
        vecs = [(a * sx, b * sy) for a in range(abs(dx) + 1) for b in range(abs(dy) + 1) if (a, b) != (0, 0)]
    else:
        vecs = [(a, b) for a in range(-radius, radius + 1) for b in range(-radius, radius + 1) if (a, b) != (0, 0)]
    vecs.sort()
    norms = [math.hypot(a, b) for a, b in vecs]
    hi = length + tol + 1e-12
    out = set()

    def rec(start, k, px, py, ln, chosen):
        # prune: what is left cannot be shorter than the straight remainder
        if ln + math.hypot(dx - px, dy - py) > hi:
            return
        if k == n_segments:
            if (px, py) == (dx, dy) and abs(ln - length) <= tol + 1e-12:
                out.add((tuple(chosen), round(ln, 9)))
            return
        for i in range(start, len(vecs)):
            a, b = vecs[i]
            chosen.append((a, b))
            rec(i, k + 1, px + a, py + b, ln + norms[i], chosen)
            chosen.pop()

    rec(0, 0, 0, 0, 0.0, [])
    return sorted(out)


