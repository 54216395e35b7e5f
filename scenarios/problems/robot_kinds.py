"""The robot-kind registry: every ``[robot] kind`` of a scenario file, registered in one place.

A ``RobotKind`` names what the rest of motionlab needs to handle one robot
model: its TOML ``[robot]`` table parser (and writer, where scenarios of that
kind can be saved), its C-space builder (and an fcl-backed one, where that
exists for comparison), and its viewer scene builder. Adding a robot kind is
one model in ``motionlab.robots``, one C-space in ``motionlab.planning.cspace``,
one scene in its domain folder, and one entry in ``KINDS``.

The two ``[robot]`` tables (numbers are examples)::

    [robot]
    kind = "disks"
    radii = [0.1, 0.05]
    start = [[0.2, 0.2], [1.8, 0.8]]
    goal  = [[1.8, 0.2], [0.2, 0.8]]

    [robot]
    kind = "diff_drive"
    wheel_base = 0.4                 # distance between the wheels (> 0)
    wheel_radius = 0.2               # (> 0)
    max_wheel_speed = 3.0            # optional, rad/s
    footprint = [[-0.25, -0.25], [0.3, -0.25], [0.35, 0.0], [0.3, 0.25], [-0.25, 0.25]]
    start = [0.0, 0.0, 0.0]          # x, y, theta
    goal = [3.2, 1.3]                # x, y (heading free) or x, y, theta

A differential drive's footprint is a convex polygon in the robot frame (x
forward, y left) containing the origin, the axle midpoint the robot turns
about. The workspace bounds that reference point (see
``motionlab.planning.cspace.diff_drive``).
"""

from __future__ import annotations

import importlib
import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from types import MappingProxyType
from typing import TYPE_CHECKING, Any

from motionlab.geometry.errors import InputError
from motionlab.geometry.shapes import meaningful_polygon
from motionlab.geometry.validation import bounded_array, bounded_float, described, meaningful_length, require_type, short_repr
from motionlab.planning.cspace.protocol import FullCSpace, require_valid_endpoints
from motionlab.planning.problem import Robot, Scenario, robot_of
from motionlab.robots.diff_drive import DiffDrive
from motionlab.robots.disk_fleet import DiskFleet

if TYPE_CHECKING:
    from motionlab.planning.result import PlannerGraph
    from motionlab.scenarios.viewer.scene import Viewer

RobotTable = Mapping[str, Any]
ParsedRobot = tuple[Robot, Any, Any]
"""(robot, start, goal) as read from a ``[robot]`` table; start and goal are validated by ``Scenario``."""


@dataclass(frozen=True)
class RobotKind:
    """One robot kind.

    Attributes
    ----------
    name
        The ``[robot] kind`` value, e.g. ``"disks"``.
    model
        The robot model class in ``motionlab.robots``.
    parse
        (``[robot]`` table, workspace diagonal) -> (robot, start, goal); raises
        ``InputError`` naming ``robot.<key>``, also for a size below
        ``MIN_RELATIVE_SIZE`` of the workspace's diagonal.
    cspace
        Scenario -> its C-space (the compiled checks).
    scene
        ``"module:function"`` of the viewer scene of one plan,
        ``(scenario, path, graph, title) -> Viewer``; imported on use, so
        reading a scenario file loads no viewer.
    write
        Scenario -> its ``[robot]`` table, or None where scenarios of this kind are not written.
    fcl_cspace
        Scenario -> a C-space with a per-state python-fcl check (the baseline), or None.
    """

    name: str
    model: type
    parse: Callable[[RobotTable, float], ParsedRobot]
    cspace: Callable[[Scenario], FullCSpace]
    scene: str
    write: Callable[[Scenario], dict[str, Any]] | None = None
    fcl_cspace: Callable[[Scenario], FullCSpace] | None = None

    def plan_scene(self, scenario: Scenario, path: object, graph: PlannerGraph | None = None, title: str | None = None) -> Viewer:
        """The viewer scene of a plan of ``scenario`` (the kind's ``scene`` builder)."""
        builder: Callable[..., Viewer] = _imported(self.scene)
        return builder(scenario, path, graph, title)


def _imported(target: str) -> Any:
    """The attribute named by ``"module:attribute"``, importing its module now."""
    module, attribute = target.split(":")
    return getattr(importlib.import_module(module), attribute)


def _built_on_use(target: str) -> Callable[[Scenario], FullCSpace]:
    """The C-space class named by ``"module:Class"`` as a builder that imports it on its first call.

    So reading or refusing a scenario file loads none of the compiled kernels (numba, scipy, fcl):
    that took about 2 s before ``motionlab plan`` could name a bad field.
    """

    def build(scenario: Scenario) -> FullCSpace:
        cspace: FullCSpace = _imported(target)(scenario)
        return cspace

    build.__qualname__ = build.__name__ = target.rsplit(":", 1)[1]
    return build


def _configurations(robot: Robot, table: RobotTable) -> ParsedRobot:
    """(robot, start, goal) with start and goal validated by the robot model, errors naming ``robot.<key>``."""
    configurations = []
    for key in ("start", "goal"):
        try:
            configurations.append(robot.validate_configuration(table[key], key))
        except InputError as error:
            raise InputError(f"robot.{error}") from None
    return robot, configurations[0], configurations[1]


WORKSPACE = "the workspace's diagonal"
"""What the extent of a scenario's sizes is, in messages."""


def _disk_robot(table: RobotTable, extent: float) -> ParsedRobot:
    unknown = set(table) - {"kind", "radii", "start", "goal"}
    if unknown:
        raise InputError(f"robot: unknown keys {', '.join(sorted(unknown))}; expected kind, radii, start, goal")
    for key in ("radii", "start", "goal"):
        if key not in table:
            raise InputError(f"robot.{key}: missing")
    radii = table["radii"]
    if not isinstance(radii, list):
        raise InputError(f"robot.radii: expected a list of numbers, got {described(radii)}")
    fleet = DiskFleet(bounded_array(radii, "robot.radii", (None,)))
    for k, radius in enumerate(fleet.radii):
        meaningful_length(radius, f"robot.radii[{k}]", extent, WORKSPACE, "a radius")
    return _configurations(fleet, table)


def _disk_table(scenario: Scenario) -> dict[str, Any]:
    fleet = robot_of(scenario, DiskFleet)
    n = fleet.count
    return {
        "kind": "disks",
        "radii": fleet.radii.tolist(),
        "start": scenario.start.reshape(n, 2).tolist(),
        "goal": scenario.goal.reshape(n, 2).tolist(),
    }


MAX_FOOTPRINT_VERTICES = 100
"""Most vertices of a differential drive's footprint. Every pose check and edge check costs in
proportion to them, and the lattice and C-obstacle estimates were measured on footprints of a few
vertices: 100 plan the built-in room at ``--res 0.25`` in ~2 s and ~260 MB (300 took 15 s and 1 GB,
1,000 ran out of memory)."""


_DIFF_DRIVE_KEYS = {"kind", "wheel_base", "wheel_radius", "max_wheel_speed", "footprint", "start", "goal"}


def _diff_drive_robot(table: RobotTable, extent: float) -> ParsedRobot:
    unknown = set(table) - _DIFF_DRIVE_KEYS
    if unknown:
        raise InputError(f"robot: unknown keys for kind 'diff_drive': {', '.join(sorted(unknown))}")
    for key in ("wheel_base", "wheel_radius", "footprint", "start", "goal"):
        if key not in table:
            raise InputError(f"robot.{key}: missing")
    if isinstance(table["footprint"], list) and len(table["footprint"]) > MAX_FOOTPRINT_VERTICES:
        raise InputError(f"robot.footprint: {len(table['footprint']):,} vertices: expected at most {MAX_FOOTPRINT_VERTICES}")
    speed = table.get("max_wheel_speed")
    robot = DiffDrive(
        table["wheel_base"],
        table["wheel_radius"],
        bounded_array(table["footprint"], "robot.footprint", (None, 2)),
        None if speed is None else bounded_float(speed, "robot.max_wheel_speed"),
    )
    meaningful_polygon(robot.footprint, "robot.footprint", extent, WORKSPACE)
    _refuse_nan_heading(table["goal"])
    return _configurations(robot, table)


def _refuse_nan_heading(goal: object) -> None:
    """Refuse a file's ``goal = [x, y, nan]``: the library reads a NaN heading as free, a file writes ``[x, y]`` for that."""
    if isinstance(goal, list) and len(goal) == 3 and isinstance(goal[2], float) and math.isnan(goal[2]):
        raise InputError("robot.goal heading: expected a finite number, got nan; write goal = [x, y] for a free heading")


KINDS: Mapping[str, RobotKind] = MappingProxyType({
    kind.name: kind
    for kind in (
        RobotKind(
            "disks",
            DiskFleet,
            _disk_robot,
            _built_on_use("motionlab.planning.cspace.disk_fleet:DiskFleetCSpace"),
            "motionlab.scenarios.disks.scene:plan_scene",
            write=_disk_table,
            fcl_cspace=_built_on_use("motionlab.planning.cspace.disk_fleet_fcl:FclDiskFleetCSpace"),
        ),
        RobotKind(
            "diff_drive",
            DiffDrive,
            _diff_drive_robot,
            _built_on_use("motionlab.planning.cspace.diff_drive:SE2CSpace"),
            "motionlab.scenarios.ddrive.scene:plan_scene",
        ),
    )
})
"""``[robot] kind`` -> its registration."""


def parse_robot(table: object, extent: float) -> ParsedRobot:
    """Parse a ``[robot]`` table of any registered kind into (robot, start, goal); ``extent`` is the workspace's diagonal."""
    if table is None:
        raise InputError("robot: missing [robot] table")
    if not isinstance(table, Mapping):
        raise InputError(f"robot: expected a [robot] table, got {described(table)}")
    if "kind" not in table:
        raise InputError(f"robot.kind: missing (expected one of {', '.join(KINDS)})")
    kind = table["kind"]
    if not isinstance(kind, str) or kind not in KINDS:
        raise InputError(f"robot.kind: expected one of {', '.join(KINDS)}, got {short_repr(kind)}")
    return KINDS[kind].parse(table, extent)


def kind_of(scenario: Scenario) -> RobotKind:
    """The registered kind of ``scenario``'s robot; an ``InputError`` naming ``scenario`` if it is not a ``Scenario``."""
    require_type(scenario, Scenario, "scenario", "a Scenario")
    for kind in KINDS.values():
        if type(scenario.robot) is kind.model:
            return kind
    raise TypeError(f"no robot kind registered for robot type {type(scenario.robot).__name__}")


def cspace_for(scenario: Scenario) -> FullCSpace:
    """Build the C-space of ``scenario`` and check that its start and goal are valid.

    Raises
    ------
    ScenarioError
        If the start or goal is in collision or outside the workspace; the
        message names the disks and obstacles involved.
    """
    cspace = kind_of(scenario).cspace(scenario)
    require_valid_endpoints(cspace, scenario.name, scenario.start, scenario.goal)
    return cspace
