"""The one colour palette of every viewer scene (0xRRGGBB integers) and its helpers.

The named colours are matplotlib's ``tab10``, so a scene and the PNG figure
of the same result agree. Robots take ``ROBOT_COLORS`` in turn: tab10
without red (reserved for collisions and paths) and grey (obstacles).
"""

from __future__ import annotations

import numpy as np

from motionlab.geometry.types import Array

BLUE = 0x1F77B4
ORANGE = 0xFF7F0E
GREEN = 0x2CA02C
RED = 0xD62728
PURPLE = 0x9467BD
BROWN = 0x8C564B
PINK = 0xE377C2
GREY = 0x7F7F7F
OLIVE = 0xBCBD22
CYAN = 0x17BECF
TAB10 = (BLUE, ORANGE, GREEN, RED, PURPLE, BROWN, PINK, GREY, OLIVE, CYAN)
"""matplotlib's ``tab10`` cycle, in its order."""

BLACK = 0x000000
WHITE = 0xFFFFFF
GOLD = 0xFFD700

ROBOT_COLORS = (BLUE, ORANGE, GREEN, PURPLE, BROWN, PINK, OLIVE, CYAN)
"""Robot k is drawn in ``ROBOT_COLORS[k % 8]`` (tab10 without red and grey)."""

OBSTACLE_COLOR = 0x6E6E6E
SHAPE_COLOR = 0x888888
"""Default colour of a shape, and of obstacles drawn beside coloured robot parts."""
OUTLINE_COLOR = 0x222222
FLOOR_COLOR = 0xF0F0F0
ROAD_COLOR = 0xBBBBBB
SURFACE_COLOR = 0x33AA33
"""Default colour of meshes: C-space surfaces."""
COLLIDING_COLOR = RED
"""Colour of anything in collision: planner-graph edges, colliding vehicles (red, used by no robot)."""
PATH_COLOR = RED
GHOST_OPACITY = 0.3


def robot_color(index: int) -> int:
    """The 0xRRGGBB colour of robot ``index``."""
    return ROBOT_COLORS[index % len(ROBOT_COLORS)]


def lighten(color: int, amount: float = 0.45) -> int:
    """``color`` moved ``amount`` (0..1) of the way towards white."""
    rgb = np.array([(color >> 16) & 255, (color >> 8) & 255, color & 255], dtype=float)
    r, g, b = np.round(rgb + amount * (255.0 - rgb)).astype(int)
    return int(r) << 16 | int(g) << 8 | int(b)


def rgb01(color: int) -> Array:
    """``color`` as (3,) RGB values in [0, 1], as point clouds take them."""
    return np.array([(color >> 16) & 255, (color >> 8) & 255, color & 255], dtype=float) / 255.0
