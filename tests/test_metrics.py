import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from agvpaper import InvalidQueryError, path_metrics
from agvpaper.grid import cell_centre


def test_paper_q2_composition():
    # 8 straight + 10 diagonal unit moves: 19 nodes and 8 + 10*sqrt(2) = 22.142 (Table 2's A* row)
    pts = [(0, 0)]
    for _ in range(10):
        pts.append((pts[-1][0] + 1, pts[-1][1] + 1))
    for _ in range(8):
        pts.append((pts[-1][0], pts[-1][1] + 1))
    m = path_metrics(pts)
    assert (m.nodes, m.turns) == (19, 1)
    assert round(m.length, 3) == 22.142


def test_turns_count_heading_changes_including_reversal():
    assert path_metrics([(0, 0), (1, 0), (2, 0)]).turns == 0
    assert path_metrics([(0, 0), (1, 0), (1, 1), (2, 1)]).turns == 2
    assert path_metrics([(0, 0), (1, 0), (0, 0)]).turns == 1  # U-turn
    assert path_metrics([(0, 0), (1, 0), (1, 0), (2, 0)]).turns == 0  # repeated point ignored


def test_any_angle_points():
    m = path_metrics([(4.5, 4.5), (7.5, 8.5), (18.5, 19.5)])
    assert m.nodes == 3 and m.turns == 1
    assert m.length == pytest.approx(5 + math.hypot(11, 11))


@pytest.mark.parametrize("bad", [[], [(0, 0, 0)], [(0, float("nan"))], "ab", [("a", 1)]])
def test_bad_points(bad):
    with pytest.raises(InvalidQueryError):
        path_metrics(bad)


@given(st.lists(st.tuples(st.integers(-20, 20), st.integers(-20, 20)), min_size=1, max_size=30))
def test_cells_and_centres_agree(cells):
    a = path_metrics(cells)
    b = path_metrics([cell_centre(c) for c in cells])
    assert (a.nodes, a.turns) == (b.nodes, b.turns)
    assert a.length == pytest.approx(b.length)
