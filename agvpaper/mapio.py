"""Reading and writing maps: the project's own text maps and the Moving AI benchmark format.

Project text maps (``data/maps/*.txt``)
---------------------------------------
One text row per grid row, either as ``0``/``1`` (1 = obstacle; separated by spaces, or
compact as in ``0010``) or as ``.``/``#`` characters (``#`` = obstacle), one style per file.
Lines starting with ``#`` followed by a space or a tab are comments (a ``.``/``#`` row never
contains a space, so a lone ``#`` is a one-cell row). A UTF-8 byte-order mark is ignored (in
every format here). One comment line must state which way the rows run, because a file has no
y axis of its own::

    # first-row: top       the first text row is the top of the drawing, y = height - 1 (y up)
    # first-row: bottom    the first text row is y = 0, drawn at the bottom (y up)

Moving AI maps (``.map``) and scenarios (``.scen``)
---------------------------------------------------
Header ``type octile`` / ``height H`` / ``width W`` / ``map``, then H rows of W characters;
``.`` ``G`` ``S`` are free, ``@`` ``O`` ``T`` ``W`` are blocked. Row 0 is the first line, drawn at
the top, so these maps get ``y_up=False``. LF and CRLF line endings are both accepted.
Scenario rows: ``bucket map width height start_x start_y goal_x goal_y optimal_length`` after
a ``version`` line.

Every reader raises :class:`~agvpaper.errors.MapFormatError` (naming the file, and the line where
there is one) for anything it cannot read: a path that is not a string or path-like, a missing
file, a directory, text that is not UTF-8, a malformed header or row.

Examples
--------
>>> import io, tempfile, pathlib
>>> d = pathlib.Path(tempfile.mkdtemp())
>>> _ = (d / "t.txt").write_text("# first-row: top\\n..#\\n...\\n")
>>> g = read_map(d / "t.txt")
>>> g.is_blocked((2, 1)), g.is_blocked((2, 0))
(True, False)
"""

from __future__ import annotations

import math
import os
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .atomic import write_text_atomic
from .errors import InvalidQueryError, MapFormatError
from .grid import MAX_CELLS, Cell, GridMap, check_map_size

__all__ = [
    "read_map",
    "write_map",
    "read_movingai_map",
    "read_movingai_scenarios",
    "Scenario",
    "read_map_file",
]

_DIRECTIVE = re.compile(r"^#\s*first-row\s*:\s*(\S+)\s*$", re.IGNORECASE)


def _as_path(path) -> Path:
    """``path`` as a :class:`~pathlib.Path`; :class:`MapFormatError` for anything else."""
    if isinstance(path, bytes) or not isinstance(path, (str, os.PathLike)):
        raise MapFormatError(f"a map path must be a string or path-like, got {type(path).__name__}")
    path = Path(path)
    if "\x00" in str(path):
        raise MapFormatError(f"{str(path)!r}: a file name cannot contain a NUL character")
    return path


def _read_lines(path) -> list[str]:
    path = _as_path(path)
    try:
        raw = path.read_bytes()
    except FileNotFoundError:
        raise MapFormatError(f"{path}: no such file") from None
    except IsADirectoryError:
        raise MapFormatError(f"{path}: is a directory, not a map file") from None
    try:
        text = raw.decode("utf-8-sig")  # strips a byte-order mark
    except UnicodeDecodeError as exc:
        raise MapFormatError(f"{path}: not UTF-8 text ({exc.reason} at byte {exc.start})") from None
    return text.replace("\r\n", "\n").replace("\r", "\n").split("\n")


def _parse_row(s: str, path, lineno: int) -> tuple[str, list[bool]]:
    """One map row as ``(style, cells)``: style ``"01"`` (digits) or ``"chars"`` (``.``/``#``)."""
    if " " in s or "\t" in s or any(c.isdigit() for c in s):
        tokens = s.split() if (" " in s or "\t" in s) else list(s)  # "0 1 0" or compact "010"
        bad = [t for t in tokens if t not in ("0", "1")]
        if bad:
            raise MapFormatError(f"{path}:{lineno}: unknown cell value {bad[0]!r} (expected 0 or 1)")
        return "01", [t == "1" for t in tokens]
    bad = [c for c in s if c not in ".#"]
    if bad:
        raise MapFormatError(f"{path}:{lineno}: unknown map character {bad[0]!r} (expected '.' or '#')")
    return "chars", [c == "#" for c in s]


def read_map(path, *, name: str | None = None) -> GridMap:
    """Read a project text map (0/1 matrix or ``.``/``#`` rows); see the module docstring.

    Parameters
    ----------
    path : str or path-like
        The map file.
    name : str, optional
        Label for the map; defaults to the file's stem.

    Returns
    -------
    GridMap
        With ``y_up=True``; rows placed according to the file's ``first-row`` line.

    Raises
    ------
    MapFormatError
        Missing or unknown ``first-row`` line, ragged rows, unknown characters, empty map;
        the message names the file and the line.
    """
    lines = _read_lines(path)
    path = _as_path(path)
    first_row = None
    style = None
    rows: list[tuple[int, list[bool]]] = []
    width = None
    for lineno, line in enumerate(lines, start=1):
        s = line.strip()
        if not s:
            continue
        m = _DIRECTIVE.match(s)
        if m:
            value = m.group(1).lower()
            if value not in ("top", "bottom"):
                raise MapFormatError(f"{path}:{lineno}: first-row must be 'top' or 'bottom', got {m.group(1)!r}")
            if first_row is not None and first_row != value:
                raise MapFormatError(f"{path}:{lineno}: first-row {value!r} contradicts an earlier 'first-row: {first_row}'")
            first_row = value
            continue
        if line.lstrip().startswith(("# ", "#\t")):
            continue  # a comment; a lone "#" is a one-cell row
        if not rows and s.split()[0].lower() in ("type", "version"):
            raise MapFormatError(f"{path}:{lineno}: this is a Moving AI {'map' if s.split()[0].lower() == 'type' else 'scenario'} "
                                 "file, not a project map: read it with read_movingai_map / read_movingai_scenarios "
                                 "(read_map_file chooses by suffix)")
        row_style, row = _parse_row(s, path, lineno)
        if style is None:
            style = row_style
        elif row_style != style:
            raise MapFormatError(f"{path}:{lineno}: row mixes styles: earlier rows are "
                                 f"{'0/1' if style == '01' else './#'}, this one is {'0/1' if row_style == '01' else './#'}")
        if width is None:
            width = len(row)
        elif len(row) != width:
            raise MapFormatError(f"{path}:{lineno}: row has {len(row)} cells, earlier rows have {width}")
        rows.append((lineno, row))
        if len(rows) * width > MAX_CELLS:
            raise MapFormatError(f"{path}:{lineno}: map exceeds the limit of {MAX_CELLS:,} cells")
    if not rows:
        raise MapFormatError(f"{path}: no map rows found")
    if first_row is None:
        raise MapFormatError(
            f"{path}: missing the line '# first-row: top' or '# first-row: bottom' that says which way y points"
        )
    arr = np.array([r for _, r in rows], dtype=bool)
    if first_row == "top":
        arr = arr[::-1]
    return GridMap(arr, y_up=True, name=name if name is not None else path.stem)


def write_map(grid: GridMap, path, *, comments: list[str] | tuple[str, ...] = (), style: str = "01") -> None:
    """Write ``grid`` as a project text map, atomically, rows in the order the map is drawn.

    A y-up map is written top row first (``# first-row: top``); a y-down map (Moving AI) is
    written row 0 first (``# first-row: bottom``), so every cell keeps its ``(x, y)``. Reading
    the file back gives the same ``blocked`` array (with ``y_up=True``, as every project map).
    ``style`` is ``"01"`` (space-separated 0/1) or ``"chars"`` (``.``/``#``).
    """
    if style not in ("01", "chars"):
        raise InvalidQueryError(f"style must be '01' or 'chars', got {style!r}")
    out = [f"# {c}" for c in comments]
    out.append("# first-row: top" if grid.y_up else "# first-row: bottom")
    for row in (grid.blocked[::-1] if grid.y_up else grid.blocked):
        if style == "01":
            out.append(" ".join("1" if b else "0" for b in row))
        else:
            out.append("".join("#" if b else "." for b in row))
    write_text_atomic(path, "\n".join(out) + "\n")


_MAI_FREE = frozenset(".GS")
_MAI_BLOCKED = frozenset("@OTW")


def read_movingai_map(path) -> GridMap:
    """Read a Moving AI ``.map`` file (``type octile``, ``height``, ``width``, ``map``).

    Returns a :class:`GridMap` with ``y_up=False`` (row 0 = first line = top).

    Raises
    ------
    MapFormatError
        Bad or missing header, wrong number of rows or columns, unknown terrain character.
    """
    lines = _read_lines(path)
    path = _as_path(path)
    header: dict[str, str] = {}
    i = 0
    expected = ("type", "height", "width", "map")
    for key in expected:
        while i < len(lines) and not lines[i].strip():
            i += 1
        if i >= len(lines):
            raise MapFormatError(f"{path}: file ends inside the header (missing '{key}')")
        parts = lines[i].split()
        if not parts or parts[0].lower() != key:
            raise MapFormatError(f"{path}:{i + 1}: expected header line '{key}', got {lines[i].strip()!r}")
        if key == "map":
            if len(parts) != 1:
                raise MapFormatError(f"{path}:{i + 1}: the 'map' line takes no value")
        else:
            if len(parts) != 2:
                raise MapFormatError(f"{path}:{i + 1}: expected '{key} VALUE', got {lines[i].strip()!r}")
            header[key] = parts[1]
        i += 1
    if header["type"] != "octile":
        raise MapFormatError(f"{path}:1: map type {header['type']!r} is not supported (only 'octile')")
    try:
        height, width = int(header["height"]), int(header["width"])
    except ValueError:
        raise MapFormatError(f"{path}: height and width must be integers") from None
    try:
        check_map_size(width, height)
    except InvalidQueryError as exc:
        raise MapFormatError(f"{path}: header: {exc}") from None
    body = lines[i:]
    while body and not body[-1].strip():
        body.pop()
    if len(body) != height:
        raise MapFormatError(f"{path}: header says height {height} but the map has {len(body)} rows")
    arr = np.zeros((height, width), dtype=bool)
    for r, line in enumerate(body):
        lineno = i + r + 1
        if len(line) != width:
            raise MapFormatError(f"{path}:{lineno}: row has {len(line)} characters, header says width {width}")
        for c, ch in enumerate(line):
            if ch in _MAI_BLOCKED:
                arr[r, c] = True
            elif ch not in _MAI_FREE:
                raise MapFormatError(f"{path}:{lineno}: unknown terrain character {ch!r} in column {c}")
    return GridMap(arr, y_up=False, name=path.stem)


@dataclass(frozen=True)
class Scenario:
    """One row of a Moving AI scenario file. ``start``/``goal`` are ``(x, y)`` cells."""

    bucket: int
    map_name: str
    width: int
    height: int
    start: Cell
    goal: Cell
    optimal_length: float


def read_movingai_scenarios(path) -> list[Scenario]:
    """Read a Moving AI ``.scen`` file (``version 1``; 9 tab- or space-separated columns).

    Raises
    ------
    MapFormatError
        Missing version line, a row with the wrong number of columns, non-numeric fields,
        a start or goal outside the width and height given in its row.
    """
    lines = _read_lines(path)
    path = _as_path(path)
    out: list[Scenario] = []
    saw_version = False
    for lineno, line in enumerate(lines, start=1):
        s = line.strip()
        if not s:
            continue
        if not saw_version:
            parts = s.split()
            if parts[0].lower() != "version":
                raise MapFormatError(f"{path}:{lineno}: expected a 'version' line first, got {s!r}")
            saw_version = True
            continue
        parts = line.split("\t") if "\t" in line else s.split()
        parts = [p.strip() for p in parts]
        if len(parts) != 9:
            raise MapFormatError(f"{path}:{lineno}: expected 9 columns, got {len(parts)}")
        try:
            bucket, w, h, sx, sy, gx, gy = (int(parts[k]) for k in (0, 2, 3, 4, 5, 6, 7))
            opt = float(parts[8])
        except ValueError:
            raise MapFormatError(f"{path}:{lineno}: non-numeric field in {s!r}") from None
        if not math.isfinite(opt) or opt < 0:
            raise MapFormatError(f"{path}:{lineno}: optimal length {parts[8]!r} is not a finite non-negative number")
        try:
            check_map_size(w, h)
        except InvalidQueryError as exc:
            raise MapFormatError(f"{path}:{lineno}: {exc}") from None
        for label, (x, y) in (("start", (sx, sy)), ("goal", (gx, gy))):
            if not (0 <= x < w and 0 <= y < h):
                raise MapFormatError(f"{path}:{lineno}: {label} ({x}, {y}) lies outside the {w}x{h} map of this row")
        out.append(Scenario(bucket, parts[1], w, h, (sx, sy), (gx, gy), opt))
    if not saw_version:
        raise MapFormatError(f"{path}: empty scenario file (no 'version' line)")
    return out


def read_map_file(path, *, name: str | None = None) -> GridMap:
    """Read a map by its file name: a Moving AI map for ``.map`` (any letter case), else a
    project text map (:func:`read_map`).

    Raises
    ------
    MapFormatError
        As :func:`read_movingai_map` or :func:`read_map`.
    """
    path = _as_path(path)
    if path.suffix.lower() == ".map":
        grid = read_movingai_map(path)
        return grid if name is None else GridMap(grid.blocked, y_up=False, name=name)
    return read_map(path, name=name)
