"""CollisionWorld (fcl broadphase manager) against closed-form and shapely distances."""

from __future__ import annotations

import numpy as np
import pytest
import shapely

from motionlab.geometry.errors import InputError
from motionlab.geometry.shapes import ConvexPolygon, Disk, OrientedBox, Pose2, Rectangle
from motionlab.geometry.world import CollisionWorld

OBSTACLES = {
    "table": Rectangle(1.0, 1.0, 2.0, 1.5),
    "post": Disk(0.2, Pose2(3.0, 0.5)),
    "crate": OrientedBox(0.3, 0.1, Pose2(0.5, 2.5, 0.7)),
    "ramp": ConvexPolygon([[0.0, 0.0], [0.6, 0.0], [0.0, 0.4]], Pose2(2.5, 2.0, -0.3)),
}


def shapely_clearance(disk: Disk) -> float:
    centre = shapely.Point(*disk.center)
    distances = []
    for shape in OBSTACLES.values():
        if isinstance(shape, Disk):
            distances.append(centre.distance(shapely.Point(*shape.center)) - shape.radius)
        else:
            distances.append(shapely.Polygon(shape.vertices()).distance(centre))
    return min(distances) - disk.radius


@pytest.fixture(scope="module")
def world() -> CollisionWorld:
    return CollisionWorld(OBSTACLES)


def test_distance_and_collides_agree_with_shapely(world: CollisionWorld) -> None:
    rng = np.random.default_rng(5)
    compared = 0
    for _ in range(2000):
        disk = Disk(rng.uniform(0.01, 0.3), Pose2(*rng.uniform([-0.5, -0.5], [3.5, 3.0])))
        expected = shapely_clearance(disk)
        if abs(expected) < 1e-4:
            continue
        compared += 1
        assert world.collides(disk) == (expected < 0)
        if expected > 0:
            assert world.distance(disk) == pytest.approx(expected, abs=1e-3)
    assert compared > 1900


def test_colliding_names_lists_every_overlapped_obstacle(world: CollisionWorld) -> None:
    assert world.colliding_names(Disk(0.1, Pose2(1.5, 1.25))) == ["table"]
    assert world.colliding_names(Disk(0.8, Pose2(2.4, 1.2))) == ["table", "post", "ramp"]
    assert world.colliding_names(Disk(0.05, Pose2(0.1, 0.1))) == []


def test_an_empty_world_never_collides() -> None:
    empty = CollisionWorld({})
    assert not empty.collides(Disk(1.0))
    assert empty.distance(Disk(1.0)) == float("inf")


@pytest.mark.parametrize(
    ("obstacles", "message"),
    [
        ([1, 2], r"^obstacles: expected a mapping of names to shapes, got \[1, 2\]$"),
        ({"a": "x"}, r"^obstacles\['a'\]: expected a Disk, Rectangle, OrientedBox or ConvexPolygon, got str$"),
        ({1: Disk(1.0)}, r"^obstacles: expected names that are strings, got the number 1$"),
    ],
)
def test_bad_obstacles_are_refused_naming_the_argument(obstacles: object, message: str) -> None:
    with pytest.raises(InputError, match=message):
        CollisionWorld(obstacles)  # type: ignore[arg-type]


@pytest.mark.parametrize("query", ["collides", "distance", "colliding_names"])
@pytest.mark.parametrize("obstacles", [OBSTACLES, {}], ids=["full", "empty"])
def test_a_query_that_is_not_a_shape_is_refused_naming_it(query: str, obstacles: dict) -> None:
    with pytest.raises(InputError, match=r"^shape: expected a Disk, Rectangle, OrientedBox or ConvexPolygon, got list$"):
        getattr(CollisionWorld(obstacles), query)([0, 0])
