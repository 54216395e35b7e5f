"""fcl's collision answers for a footprint among convex obstacles, against shapely."""

from __future__ import annotations

import math

import numpy as np
import shapely

from motionlab.geometry.fcl_shapes import fcl_collide
from motionlab.geometry.footprint_fcl import FclFootprint
from motionlab.geometry.shapes import ConvexPolygon, Pose2
from motionlab.scenarios.ddrive.room import load_ddrive_scenario

FREE_NEAR_THE_CORNER = np.array([3.61920446, 1.94978812, 2.07874469])
"""A pose 1.36 cm from the room's corner unit that fcl's default solver (libccd's GJK) called a collision."""


def _world_footprint(footprint: np.ndarray, pose: np.ndarray) -> shapely.Polygon:
    c, s = math.cos(pose[2]), math.sin(pose[2])
    return shapely.Polygon(footprint @ np.array([[c, s], [-s, c]]) + pose[:2])


def test_a_footprint_clear_of_a_convex_obstacle_does_not_collide_by_fcl() -> None:
    room = load_ddrive_scenario()
    corner = room.obstacles[room.obstacle_names.index("corner_unit")]
    footprint = np.asarray(room.robot.footprint)
    oracle = FclFootprint(footprint, room.obstacles, room.obstacle_names)
    gap = _world_footprint(footprint, FREE_NEAR_THE_CORNER).distance(shapely.Polygon(corner.vertices()))
    assert 0.013 < gap < 0.014
    assert not oracle.collides(FREE_NEAR_THE_CORNER)
    assert oracle.colliding_names(FREE_NEAR_THE_CORNER) == []
    assert not oracle.collision_matrix(FREE_NEAR_THE_CORNER[None]).any()
    assert abs(oracle.distance(FREE_NEAR_THE_CORNER) - gap) < 1e-9
    placed = ConvexPolygon(footprint, Pose2(*FREE_NEAR_THE_CORNER))
    assert not fcl_collide(placed, corner)


def test_fcl_collisions_near_a_convex_obstacle_agree_with_shapely() -> None:
    room = load_ddrive_scenario()
    corner = room.obstacles[room.obstacle_names.index("corner_unit")]
    footprint = np.asarray(room.robot.footprint)
    oracle = FclFootprint(footprint, [corner], ["corner_unit"])
    region = shapely.Polygon(corner.vertices())
    rng = np.random.default_rng(0)
    poses = rng.uniform([3.4, 1.6, -math.pi], [4.2, 2.3, math.pi], size=(20_000, 3))
    signed = [(-1.0 if (w := _world_footprint(footprint, p)).intersects(region) else w.distance(region)) for p in poses]
    decided = np.abs(signed) > 1e-6  # exact contact is rounding either way
    truth = np.array(signed) < 0
    answers = np.array([oracle.collides(p) for p in poses])
    assert 0.2 < truth[decided].mean() < 0.8
    np.testing.assert_array_equal(answers[decided], truth[decided])
