import numpy as np
import pytest

from agvpaper import GridMap, InvalidQueryError, as_cell, cell_centre, cell_of_point


def test_indexing_is_y_then_x():
    g = GridMap([[0, 1, 0], [0, 0, 0]])
    assert (g.width, g.height) == (3, 2)
    assert g.is_blocked((1, 0)) and not g.is_blocked((0, 1))
    assert g.blocked[0, 1]


def test_blocked_is_read_only_and_copied():
    a = np.zeros((2, 2), dtype=bool)
    g = GridMap(a)
    a[0, 0] = True
    assert not g.blocked[0, 0]
    with pytest.raises(ValueError):
        g.blocked[0, 0] = True


def test_paper_points_and_cells():
    assert cell_of_point((4.5, 4.5)) == (4, 4)
    assert cell_of_point((18.5, 19.5)) == (18, 19)
    assert cell_centre((12, 1)) == (12.5, 1.5)


def test_to_text_draws_y_up_with_row_zero_at_bottom():
    g = GridMap([[1, 0], [0, 0]])  # row y=0 holds the obstacle
    assert g.to_text() == "..\n#."
    assert GridMap([[1, 0], [0, 0]], y_up=False).to_text() == "#.\n.."


def test_from_rectangles_is_inclusive_and_clipped():
    g = GridMap.from_rectangles(5, 4, [(1, 1, 2, 2), (4, 3, 5, 5)])
    assert sorted((x, y) for y, x in np.argwhere(g.blocked)) == [(1, 1), (1, 2), (2, 1), (2, 2), (4, 3)]


@pytest.mark.parametrize(
    "blocked, fragment",
    [
        ([[0, 2]], "0/1"),
        ([], "non-empty 2-D"),
        ([1, 0], "non-empty 2-D"),
        ([[0.0, float("nan")]], "NaN"),
        ([["a", "b"]], "dtype"),
    ],
)
def test_bad_occupancy_raises(blocked, fragment):
    with pytest.raises(InvalidQueryError, match=fragment):
        GridMap(blocked)


@pytest.mark.parametrize("value", [(1.5, 2), (float("nan"), 1), ("1", 2), (1,), (True, 1), None, (1, 2, 3)])
def test_as_cell_rejects(value):
    with pytest.raises(InvalidQueryError):
        as_cell(value, "start")


def test_as_cell_accepts_numpy_and_integral_floats():
    assert as_cell((np.int64(3), 4.0)) == (3, 4)


def test_check_free_cell_messages():
    g = GridMap([[0, 1]])
    with pytest.raises(InvalidQueryError, match=r"goal \(1, 0\) is on an obstacle"):
        g.check_free_cell((1, 0), "goal")
    with pytest.raises(InvalidQueryError, match=r"start \(5, 0\) is off the map"):
        g.check_free_cell((5, 0), "start")
    with pytest.raises(InvalidQueryError, match=r"off the map"):
        g.check_free_cell((-1, 0), "start")


def test_equality_and_hash():
    a = GridMap([[0, 1]])
    assert a == GridMap([[False, True]]) and hash(a) == hash(GridMap([[0, 1]]))
    assert a != GridMap([[0, 1]], y_up=False)
    assert a.flipped_y() == a and GridMap([[1], [0]]).flipped_y() == GridMap([[0], [1]])


def test_pickle_round_trip_keeps_the_map_read_only_and_drops_the_cached_hash():
    import pickle

    g = GridMap.from_rectangles(4, 4, [(1, 1, 2, 2)], name="m")
    hash(g)
    h = pickle.loads(pickle.dumps(g))
    assert h == g and h.name == "m" and h.y_up == g.y_up
    assert not h.blocked.flags.writeable
    assert h._hash is None and hash(h) == hash(g)
