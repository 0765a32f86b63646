"""The paper's operation-count models of Sec. 4.3 (Eqs. 22-24, Fig. 13) and log-log slope fits.

The paper counts "the frequency of the most executed statement" as a function of ``n``, the
number of map nodes (cells):

* A* (Eq. 22): every expanded node has 8 children and, the paper says, the open list is
  re-sorted by quicksort (``n log2 n``) after each child, so one expansion costs
  ``8 n log2 n``; "assume that the A-star algorithm has gone through all the nodes" gives
  ``T = 8 n^2 log2 n``.
* Improved A* (Sec. 4.3, text after Eq. 22): the key-point pass adds ``n - 2`` adjustments,
  ``T = 8 n^2 log2 n + n - 2``.
* Ant colony (Eq. 23): ``m`` ants, ``Nc`` iterations, ``n (n + 1) / 2`` pheromone updates per
  ant walk, ``T = m Nc n (n + 1) / 2``; with ``m = sqrt(n)`` (Eq. 24)
  ``T = Nc (n^(5/2) + n^(3/2)) / 2``, plotted with ``Nc = 100`` in Fig. 13.

These are the paper's models, not ours: a binary-heap A* (:func:`agvpaper.planning.astar.astar`) does
``O(log n)`` work per push, so its cost is ``O(E log n)`` with ``E <= 8 n`` pushes, i.e.
``O(n log n)`` at worst; the notebook ``07`` measures which exponent the runs follow, with
:func:`fit_loglog_slope`.

All functions accept scalars or array-likes and return float numpy arrays (0-d for scalars).
"""

from __future__ import annotations

import numpy as np

from ..errors import InvalidQueryError

__all__ = [
    "t_astar",
    "t_improved_astar",
    "t_ant_colony",
    "t_ant",
    "t_heap_astar",
    "fit_loglog_slope",
    "PAPER_NC",
]

#: The number of ant-colony iterations Fig. 13 uses ("Nc takes 100").
PAPER_NC = 100


def _nodes(n, name: str = "n") -> np.ndarray:
    arr = np.asarray(n, dtype=float)
    if not np.all(np.isfinite(arr)):
        raise InvalidQueryError(f"{name} must be finite, got {n!r}")
    if np.any(arr < 1):
        raise InvalidQueryError(f"{name} (number of map nodes) must be >= 1, got {n!r}")
    return arr


def t_astar(n) -> np.ndarray:
    """Eq. 22: the paper's operation count of A*, ``8 n^2 log2 n``.

    Parameters
    ----------
    n : float or array_like
        Number of map nodes (cells), ``>= 1``.

    Returns
    -------
    numpy.ndarray
        ``8 * n**2 * log2(n)``, same shape as ``n``.

    Raises
    ------
    ValueError
        If some ``n`` is below 1 or not finite.

    Examples
    --------
    >>> float(t_astar(16))      # 8 * 256 * 4
    8192.0
    >>> t_astar([1, 2, 4])      # log2 1 = 0; 8*4*1; 8*16*2
    array([  0.,  32., 256.])
    """
    n = _nodes(n)
    return 8.0 * n**2 * np.log2(n)


def t_improved_astar(n) -> np.ndarray:
    """The paper's improved A* count (text after Eq. 22): ``8 n^2 log2 n + n - 2``.

    Parameters
    ----------
    n : float or array_like
        Number of map nodes, ``>= 1``.

    Returns
    -------
    numpy.ndarray
        ``t_astar(n) + n - 2``.

    Raises
    ------
    ValueError
        If some ``n`` is below 1 or not finite.

    Examples
    --------
    >>> float(t_improved_astar(16))   # 8192 + 16 - 2
    8206.0
    >>> float(t_improved_astar(400) - t_astar(400))
    398.0
    """
    n = _nodes(n)
    return t_astar(n) + n - 2.0


def t_ant_colony(n, m, nc=PAPER_NC) -> np.ndarray:
    """Eq. 23: ``m * Nc * n (n + 1) / 2`` pheromone updates for ``m`` ants and ``Nc`` iterations.

    Parameters
    ----------
    n : float or array_like
        Number of map nodes, ``>= 1``.
    m : float or array_like
        Number of ants (broadcast against ``n``).
    nc : float or array_like, default 100
        Number of iterations (``PAPER_NC``).

    Returns
    -------
    numpy.ndarray

    Raises
    ------
    ValueError
        If some ``n`` is below 1 or not finite, or ``m`` / ``nc`` is negative.

    Examples
    --------
    >>> float(t_ant_colony(4, m=2, nc=10))   # 2 * 10 * 4 * 5 / 2
    200.0
    >>> t_ant_colony([1, 3], m=1, nc=1)       # 1*2/2, 3*4/2
    array([1., 6.])
    """
    n = _nodes(n)
    m = np.asarray(m, dtype=float)
    nc = np.asarray(nc, dtype=float)
    if np.any(m < 0) or np.any(nc < 0):
        raise InvalidQueryError(f"ants m and iterations nc must be >= 0, got m={m!r}, nc={nc!r}")
    return m * nc * n * (n + 1.0) / 2.0


def t_ant(n, nc=PAPER_NC) -> np.ndarray:
    """Eq. 24: Eq. 23 with ``m = sqrt(n)`` ants, ``Nc (n^(5/2) + n^(3/2)) / 2``.

    Parameters
    ----------
    n : float or array_like
        Number of map nodes, ``>= 1``.
    nc : float or array_like, default 100
        Number of iterations (Fig. 13 uses 100).

    Returns
    -------
    numpy.ndarray

    Raises
    ------
    ValueError
        If some ``n`` is below 1 or not finite, or ``nc`` is negative.

    Examples
    --------
    >>> float(t_ant(16))                 # 100 * (4**5 + 4**3) / 2 = 100 * (1024 + 64) / 2
    54400.0
    >>> float(t_ant(16)) == float(t_ant_colony(16, m=4))
    True
    >>> t_ant([1, 4], nc=2)              # 2*(1+1)/2; 2*(32+8)/2
    array([ 2., 40.])
    """
    n = _nodes(n)
    return t_ant_colony(n, np.sqrt(n), nc)


def t_heap_astar(n) -> np.ndarray:
    """A textbook bound for a binary-heap A* that expands all ``n`` nodes: ``8 n log2 n``.

    Every node is expanded once; each of its at most 8 children costs at most one heap push
    (``O(log2 n)``). This is the model the measurements follow, given here for comparison with
    Eq. 22 (which has an extra factor ``n`` from re-sorting the open list per child).

    Parameters
    ----------
    n : float or array_like
        Number of map nodes, ``>= 1``.

    Returns
    -------
    numpy.ndarray

    Examples
    --------
    >>> float(t_heap_astar(16))          # 8 * 16 * 4
    512.0
    >>> float(t_astar(16) / t_heap_astar(16))   # Eq. 22 is n times this
    16.0
    """
    n = _nodes(n)
    return 8.0 * n * np.log2(n)


def fit_loglog_slope(n, t) -> tuple[float, float]:
    """Least-squares fit of ``log t = slope * log n + intercept``; return ``(slope, intercept)``.

    Natural logarithms; ``exp(intercept)`` is the constant in ``t ~ c n^slope``.

    Parameters
    ----------
    n, t : array_like
        Positive sizes and costs of equal length (at least two distinct ``n``).

    Returns
    -------
    (float, float)
        The fitted exponent and the log of the constant.

    Raises
    ------
    ValueError
        If the arrays differ in length, have fewer than two distinct ``n``, or hold values
        that are not positive and finite.

    Examples
    --------
    >>> s, c = fit_loglog_slope([10, 100, 1000], [3e2, 3e4, 3e6])   # t = 3 n^2
    >>> round(s, 12), round(float(np.exp(c)), 9)
    (2.0, 3.0)
    >>> s, _ = fit_loglog_slope([1e4, 1e5, 1e6], t_ant([1e4, 1e5, 1e6]))  # n^(5/2) dominates
    >>> abs(s - 2.5) < 0.01
    True
    """
    x = np.asarray(n, dtype=float).ravel()
    y = np.asarray(t, dtype=float).ravel()
    if x.shape != y.shape:
        raise InvalidQueryError(f"n and t must have the same length, got {x.size} and {y.size}")
    if not (np.all(np.isfinite(x)) and np.all(np.isfinite(y)) and np.all(x > 0) and np.all(y > 0)):
        raise InvalidQueryError("n and t must be positive and finite for a log-log fit")
    if np.unique(x).size < 2:
        raise InvalidQueryError("a slope needs at least two distinct values of n")
    slope, intercept = np.polyfit(np.log(x), np.log(y), 1)
    return float(slope), float(intercept)
