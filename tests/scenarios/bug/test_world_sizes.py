"""``.world`` polygons and holes too small to mean anything next to the bounds are refused by the one size rule
(``meaningful_polygon``: 1e-7 of the bounds' diagonal), naming file, line and item; the oracle of a polygon's size
is shapely's bounding box."""

from __future__ import annotations

import math
import re

import pytest
import shapely

from motionlab.geometry.validation import MIN_RELATIVE_SIZE
from motionlab.scenarios.bug.worlds import WorldFileError, parse_world

HEADER = "bounds 0 0 20 10\nstart 1 5\ngoal 19 5\n"
FLOOR = MIN_RELATIVE_SIZE * math.hypot(20.0, 10.0)
"""The smallest bounding-box diagonal these bounds accept (before rounding up to 3 digits): 2.236e-6."""


def _square(x: float, y: float, side: float) -> str:
    return f"{x} {y}  {x + side} {y}  {x + side} {y + side}  {x} {y + side}"


def _diagonal(vertices: str) -> float:
    """The bounding-box diagonal of ``vertices`` ('x y x y ...'), by shapely."""
    numbers = [float(v) for v in vertices.split()]
    xmin, ymin, xmax, ymax = shapely.Polygon(list(zip(numbers[::2], numbers[1::2]))).bounds
    return math.hypot(xmax - xmin, ymax - ymin)


@pytest.mark.parametrize(
    ("lines", "line", "item", "ring"),
    [
        (f"polygon tiny {_square(5, 5, 1e-6)}\n", 4, "polygon 'tiny'", _square(5, 5, 1e-6)),
        (f"polygon ring {_square(10, 1, 8)}\nhole ring {_square(12, 3, 1e-6)}\n", 5, "hole 'ring'", _square(12, 3, 1e-6)),
    ],
)
def test_a_polygon_or_hole_below_the_floor_is_refused_by_line(lines: str, line: int, item: str, ring: str) -> None:
    assert _diagonal(ring) < FLOOR
    with pytest.raises(WorldFileError) as error:
        parse_world(HEADER + lines, "w.world")
    smallest = float(re.search(r"at least (\S+) ", str(error.value)).group(1))  # type: ignore[union-attr]
    assert FLOOR <= smallest <= FLOOR * 1.005  # rounded up to 3 digits
    assert str(error.value) == (
        f"w.world:{line}: {item}: expected a bounding-box diagonal of at least {smallest:g} "
        f"({MIN_RELATIVE_SIZE:g} of the bounds' diagonal {math.hypot(20.0, 10.0):.6g}), got {_diagonal(ring):.3g}"
    )


def test_a_polygon_just_above_the_floor_loads() -> None:
    ring = _square(5, 5, 2e-6)
    assert _diagonal(ring) > FLOOR * 1.005
    (tiny,) = parse_world(HEADER + f"polygon tiny {ring}\n", "w.world").obstacles
    assert shapely.Polygon(tiny.outer).area == pytest.approx(4e-12)


def test_a_polygon_wider_than_the_coordinate_limit_loads() -> None:
    """Coordinates are within +-1e6, a diagonal may be longer: only the floor applies to it."""
    text = "bounds -1000000 -1000000 1000000 1000000\nstart -900000 900000\ngoal 900000 900000\n"
    (wide,) = parse_world(text + "polygon wide -900000 -900000 900000 -900000 0 500000\n", "w.world").obstacles
    xmin, ymin, xmax, ymax = shapely.Polygon(wide.outer).bounds
    assert math.hypot(xmax - xmin, ymax - ymin) > 1e6
