from pathlib import Path

import numpy as np
import pytest

from agvpaper import MapFormatError, read_map, read_movingai_map, read_movingai_scenarios, write_map
from agvpaper.paper.locations import maps_dir, movingai_dir


def _w(tmp_path, name, text, mode="w"):
    p = tmp_path / name
    if mode == "wb":
        p.write_bytes(text)
    else:
        p.write_text(text)
    return p


def test_read_map_orientations(tmp_path):
    top = read_map(_w(tmp_path, "a.txt", "# first-row: top\n1 0\n0 0\n"))
    bottom = read_map(_w(tmp_path, "b.txt", "# first-row: bottom\n1 0\n0 0\n"))
    assert top.is_blocked((0, 1)) and not top.is_blocked((0, 0))
    assert bottom.is_blocked((0, 0)) and not bottom.is_blocked((0, 1))
    chars = read_map(_w(tmp_path, "c.txt", "# a comment\n# \n# first-row: top\n#.\n..\n"))
    assert chars == top


def test_write_map_round_trip(tmp_path):
    rng = np.random.default_rng(1)
    from agvpaper import GridMap

    g = GridMap(rng.random((7, 5)) < 0.3)
    for style in ("01", "chars"):
        write_map(g, tmp_path / f"m_{style}.txt", comments=["made by a test"], style=style)
        assert read_map(tmp_path / f"m_{style}.txt") == g
    assert not list(tmp_path.glob(".*.tmp"))


@pytest.mark.parametrize(
    "text, fragment",
    [
        ("1 0\n0 0\n", "missing the line '# first-row"),
        ("# first-row: left\n1 0\n", "first-row must be"),
        ("# first-row: top\n1 0\n0 0 0\n", r"x\.txt:3: row has 3 cells, earlier rows have 2"),
        ("# first-row: top\n1 2\n", r"x\.txt:2: unknown cell value '2'"),
        ("# first-row: top\n#.x\n", r"x\.txt:2: unknown map character 'x'"),
        ("# first-row: top\n", "no map rows"),
    ],
)
def test_read_map_errors_name_file_and_line(tmp_path, text, fragment):
    with pytest.raises(MapFormatError, match=fragment):
        read_map(_w(tmp_path, "x.txt", text))


def test_missing_file(tmp_path):
    with pytest.raises(MapFormatError, match="no such file"):
        read_map(tmp_path / "nope.txt")


def test_movingai_crlf_and_terrain(tmp_path):
    text = b"type octile\r\nheight 2\r\nwidth 3\r\nmap\r\n.GS\r\n@OT\r\n"
    g = read_movingai_map(_w(tmp_path, "t.map", text, "wb"))
    assert g.shape == (2, 3) and not g.y_up
    assert g.blocked.tolist() == [[False, False, False], [True, True, True]]


def test_boston_crlf_equals_its_lf_copy(tmp_path):
    src = movingai_dir() / "Boston_0_256.map"
    assert b"\r\n" in src.read_bytes()
    lf = _w(tmp_path, "lf.map", src.read_bytes().replace(b"\r\n", b"\n"), "wb")
    assert read_movingai_map(src) == read_movingai_map(lf)


@pytest.mark.parametrize(
    "text, fragment",
    [
        ("type octile\nheight 2\nwidth 2\nmap\n..\n.\n", r"t\.map:6: row has 1 characters, header says width 2"),
        ("type octile\nheight 3\nwidth 2\nmap\n..\n..\n", "header says height 3 but the map has 2 rows"),
        ("type octile\nwidth 2\nheight 2\nmap\n..\n..\n", r"t\.map:2: expected header line 'height'"),
        ("type octile\nheight 2\nwidth 2\nmap\n.x\n..\n", r"t\.map:5: unknown terrain character 'x'"),
        ("type hex\nheight 1\nwidth 1\nmap\n.\n", "not supported"),
        ("type octile\nheight two\nwidth 1\nmap\n.\n", "must be integers"),
        ("type octile\nheight 1\n", "ends inside the header"),
    ],
)
def test_movingai_map_errors(tmp_path, text, fragment):
    with pytest.raises(MapFormatError, match=fragment):
        read_movingai_map(_w(tmp_path, "t.map", text))


def test_scenarios_parse():
    sc = read_movingai_scenarios(movingai_dir() / "den312d.map.scen")
    assert len(sc) == 290
    first = sc[0]
    assert first.map_name == "den312d.map" and (first.width, first.height) == (65, 81)
    assert isinstance(first.start, tuple) and all(isinstance(v, int) for v in first.start + first.goal)


@pytest.mark.parametrize(
    "text, fragment",
    [
        ("0\tm.map\t4\t4\t0\t0\t1\t1\t1.4\n", r"s\.scen:1: expected a 'version' line"),
        ("version 1\n0\tm.map\t4\t4\t0\t0\t1\t1\n", r"s\.scen:2: expected 9 columns, got 8"),
        ("version 1\n0\tm.map\t4\t4\t0\tzero\t1\t1\t1.4\n", r"s\.scen:2: non-numeric field"),
        ("version 1\n0\tm.map\t4\t4\t0\t0\t9\t1\t1.4\n", r"s\.scen:2: goal \(9, 1\) lies outside the 4x4 map"),
        ("version 1\n0\tm.map\t0\t4\t0\t0\t0\t1\t1.4\n", r"s\.scen:2: map size must be positive"),
        ("version 1\n0\tm.map\t4\t4\t0\t0\t1\t1\tnan\n", "not a finite"),
        ("", "empty scenario file"),
    ],
)
def test_scenario_errors(tmp_path, text, fragment):
    with pytest.raises(MapFormatError, match=fragment):
        read_movingai_scenarios(_w(tmp_path, "s.scen", text))


def test_committed_maps_read():
    for p in sorted(maps_dir().glob("*.txt")):
        g = read_map(p)
        assert g.y_up and g.width > 0
    top = read_map(maps_dir() / "canonical_aco_20x20_top.txt")
    bottom = read_map(maps_dir() / "canonical_aco_20x20_bottom.txt")
    assert top.shape == (20, 20) and bottom == top.flipped_y()
    # MATLAB cell (i=1, j=7) is an obstacle: our (6, 19) in "top", (6, 0) in "bottom"
    assert top.is_blocked((6, 19)) and bottom.is_blocked((6, 0))
    assert not top.is_blocked((0, 19))


def test_compact_01_rows_and_conflicting_directives(tmp_path):
    a = read_map(_w(tmp_path, "a.txt", "# first-row: top\n10\n00\n"))
    assert a == read_map(_w(tmp_path, "b.txt", "# first-row: top\n1 0\n0 0\n"))
    with pytest.raises(MapFormatError, match=r"c\.txt:2: first-row 'bottom' contradicts"):
        read_map(_w(tmp_path, "c.txt", "# first-row: top\n# first-row: bottom\n10\n"))


def test_read_map_rejects_non_path():
    with pytest.raises(MapFormatError, match="path-like"):
        read_map(5)


def test_write_map_keeps_cells_of_a_y_down_map(tmp_path):
    g = read_movingai_map(movingai_dir() / "maze-32-32-2.map")
    write_map(g, tmp_path / "m.txt")
    back = read_map(tmp_path / "m.txt")
    assert np.array_equal(back.blocked, g.blocked) and back.y_up
