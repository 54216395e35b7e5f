"""The whole bad-input matrix across every command: exit 2, one line naming the flag or field, no traceback, no warning.

Each case is a command line (files are written into a temporary directory:
malformed scenario, room, environment and world files, and the non-regular
files a hostile user might name: a directory, ``/dev/zero``, a FIFO, a 17 MiB
file). The expected text is what the one error line must contain: the flag
(``--time``), the file field (``robot.radii``), or the file and line
(``w.world:3``). Argument-syntax errors that argparse reports itself (a word
where ``type=int`` expects a number, an unknown choice) print argparse's usage
as well and are not part of this matrix.

Runs in-process (``main``), so the cases are fast; every warning raised while
a case runs (numpy's included) is recorded and fails the case, since none may
reach a terminal.
"""

from __future__ import annotations

import os
import warnings
from pathlib import Path

import pytest

from motionlab.scenarios.cli import main

REPO = Path(__file__).resolve().parents[3]
ROOM = (REPO / "scenarios" / "ddrive" / "data" / "room.toml").read_text(encoding="utf-8")
ENV = "0.0 0.0 2.0 1.5 0\n2.63 0.71 0.45 0.30 0.3\n"
WORLD = "bounds 0 0 20 10\nstart 1 5\ngoal 19 5\npolygon block 4 3.5 7 3.5 7 6.5 4 6.5\n"
SCENARIO = """name = "m"
workspace = [0.0, 0.0, 2.0, 1.0]
[robot]
kind = "disks"
radii = [0.1, 0.05]
start = [[0.2, 0.2], [1.8, 0.8]]
goal  = [[1.8, 0.2], [0.2, 0.8]]
[[obstacles]]
rect = [0.9, 0.0, 1.1, 0.4]
[[obstacles]]
circle = [1.0, 0.8, 0.1]
[[obstacles]]
polygon = [[1.4, 0.4], [1.6, 0.4], [1.5, 0.6]]
name = "wedge"
"""


def _edit(text: str, old: str, new: str) -> str:
    assert old in text, old
    return text.replace(old, new, 1)


SCENARIO_CASES = {
    # name: (edit of the valid scenario, what the error line must contain)
    "ws-strings": (("workspace = [0.0, 0.0, 2.0, 1.0]", 'workspace = ["0", "0", "2", "1"]'), "workspace: expected numbers"),
    "ws-bool": (("workspace = [0.0, 0.0, 2.0, 1.0]", "workspace = [0.0, 0.0, true, 1.0]"), "workspace: expected numbers, got a boolean"),
    "ws-huge": (("workspace = [0.0, 0.0, 2.0, 1.0]", "workspace = [0.0, 0.0, 1e308, 1.0]"), "workspace: expected numbers within +-1e6"),
    "ws-inf": (("workspace = [0.0, 0.0, 2.0, 1.0]", "workspace = [0.0, 0.0, inf, 1.0]"), "workspace: expected finite numbers"),
    "ws-nan": (("workspace = [0.0, 0.0, 2.0, 1.0]", "workspace = [nan, 0.0, 2.0, 1.0]"), "workspace: expected finite numbers"),
    "ws-three": (("workspace = [0.0, 0.0, 2.0, 1.0]", "workspace = [0.0, 0.0, 2.0]"), "workspace: expected 4 numbers, got 3"),
    "ws-inverted": (("workspace = [0.0, 0.0, 2.0, 1.0]", "workspace = [2.0, 0.0, 0.0, 1.0]"), "workspace: expected xmin < xmax"),
    "ws-table": (("workspace = [0.0, 0.0, 2.0, 1.0]", "workspace = {x = 1}"), "workspace: expected 4 numbers"),
    "ws-missing": (("workspace = [0.0, 0.0, 2.0, 1.0]\n", ""), "workspace: missing"),
    "radii-string": (("radii = [0.1, 0.05]", 'radii = ["0.1", 0.05]'), "robot.radii: expected numbers"),
    "radii-bool": (("radii = [0.1, 0.05]", "radii = [true, 0.05]"), "robot.radii: expected numbers, got a boolean"),
    "radii-negative": (("radii = [0.1, 0.05]", "radii = [-0.1, 0.05]"), "robot.radii[0]: expected a positive radius"),
    "radii-empty": (("radii = [0.1, 0.05]", "radii = []"), "robot.radii"),
    "radii-scalar": (("radii = [0.1, 0.05]", "radii = 0.1"), "robot.radii: expected a list of numbers"),
    "radii-nested": (("radii = [0.1, 0.05]", "radii = [[0.1], [0.05]]"), "robot.radii"),
    "start-strings": (("start = [[0.2, 0.2], [1.8, 0.8]]", 'start = [["0.2", "0.2"], [1.8, 0.8]]'), "robot.start: expected 2 points"),
    "start-short": (("start = [[0.2, 0.2], [1.8, 0.8]]", "start = [[0.2, 0.2]]"), "robot.start: expected 2 points of 2 coordinates"),
    "start-outside": (("start = [[0.2, 0.2], [1.8, 0.8]]", "start = [[0.2, 0.2], [5.0, 0.8]]"), "scenario 'm': start is invalid: disk 1 at (5, 0.8) with radius 0.05 leaves the workspace"),
    "start-collides": (("start = [[0.2, 0.2], [1.8, 0.8]]", "start = [[0.2, 0.2], [0.25, 0.2]]"), "scenario 'm': start is invalid: disks 0 and 1 collide"),
    "goal-in-wall": (("goal  = [[1.8, 0.2], [0.2, 0.8]]", "goal  = [[1.0, 0.2], [0.2, 0.8]]"), "scenario 'm': goal is invalid: disk 0 at (1, 0.2) collides with obstacle 'rect0'"),
    "goal-missing": (("goal  = [[1.8, 0.2], [0.2, 0.8]]\n", ""), "robot.goal: missing"),
    "kind-unknown": (('kind = "disks"', 'kind = "tank"'), "robot.kind: expected one of disks, diff_drive, got 'tank'"),
    "kind-list": (('kind = "disks"', 'kind = ["disks"]'), "robot.kind: expected one of"),
    "robot-extra-key": (("radii = [0.1, 0.05]", "radii = [0.1, 0.05]\nspeed = 3"), "robot: unknown keys speed"),
    "top-extra-key": (('name = "m"', 'name = "m"\ncolor = "red"'), "unknown top-level keys: color"),
    "name-number": (('name = "m"', "name = 7"), "name: expected a string, got 7"),
    "description-list": (('name = "m"', 'name = "m"\ndescription = [1]'), "description: expected a string"),
    "obstacles-number": (('name = "m"', 'name = "m"\nobstacles = 3'), "malformed TOML"),
    "obstacle-unknown": (("rect = [0.9, 0.0, 1.1, 0.4]", "square = [0.9, 0.0, 1.1, 0.4]"), "obstacles[0]: unknown keys square"),
    "obstacle-two-kinds": (("rect = [0.9, 0.0, 1.1, 0.4]", "rect = [0.9, 0.0, 1.1, 0.4]\ncircle = [1, 1, 1]"), "obstacles[0]: expected exactly one obstacle kind"),
    "rect-inverted": (("rect = [0.9, 0.0, 1.1, 0.4]", "rect = [1.1, 0.0, 0.9, 0.4]"), "obstacles[0].rect: expected xmin < xmax"),
    "rect-strings": (("rect = [0.9, 0.0, 1.1, 0.4]", 'rect = [0.9, "0", 1.1, 0.4]'), "obstacles[0].rect: expected numbers"),
    "circle-radius": (("circle = [1.0, 0.8, 0.1]", "circle = [1.0, 0.8, -0.1]"), "obstacles[1].circle: expected a positive radius"),
    "circle-count": (("circle = [1.0, 0.8, 0.1]", "circle = [1.0, 0.8]"), "obstacles[1].circle: expected 3 numbers, got 2"),
    "circle-huge": (("circle = [1.0, 0.8, 0.1]", "circle = [1.0, 0.8, 1e7]"), "obstacles[1].circle: expected numbers within +-1e6"),
    "polygon-concave": (("polygon = [[1.4, 0.4], [1.6, 0.4], [1.5, 0.6]]", "polygon = [[1.4, 0.4], [1.6, 0.4], [1.5, 0.45], [1.5, 0.6]]"), "obstacles[2].polygon"),
    "polygon-two": (("polygon = [[1.4, 0.4], [1.6, 0.4], [1.5, 0.6]]", "polygon = [[1.4, 0.4], [1.6, 0.4]]"), "obstacles[2].polygon: expected at least 3 vertices"),
    "polygon-strings": (("polygon = [[1.4, 0.4], [1.6, 0.4], [1.5, 0.6]]", 'polygon = [["1.4", 0.4], [1.6, 0.4], [1.5, 0.6]]'), "obstacles[2].polygon: expected numbers"),
    "polygon-deep": (("polygon = [[1.4, 0.4], [1.6, 0.4], [1.5, 0.6]]", "polygon = [[[1.4, 0.4]], [1.6, 0.4], [1.5, 0.6]]"), "obstacles[2].polygon[0][0]: nested 5 levels deep; a scenario file needs at most 4"),
    "obstacle-name-number": (('name = "wedge"', "name = 3"), "obstacles[2].name: expected a string"),
    "obstacle-names-repeat": (('name = "wedge"', 'name = "rect0"'), "obstacles: obstacle names must be unique"),
    "radii-5000-deep": (("radii = [0.1, 0.05]", "radii = " + "[" * 5000 + "]" * 5000), "arrays or tables nested too deeply to parse"),
    "toml-malformed": (("radii = [0.1, 0.05]", "radii = [0.1, 0.05"), "malformed TOML"),
    "robot-missing": (('[robot]\nkind = "disks"\nradii = [0.1, 0.05]\nstart = [[0.2, 0.2], [1.8, 0.8]]\ngoal  = [[1.8, 0.2], [0.2, 0.8]]\n', ""), "robot: missing [robot] table"),
}

ROOM_CASES = {
    "wheel-radius-string": (("wheel_radius = 0.2 ", 'wheel_radius = "0.2" '), "robot.wheel_radius: expected a number, got the string '0.2'"),
    "wheel-base-bool": (("wheel_base = 0.4 ", "wheel_base = true "), "robot.wheel_base: expected a number, got the boolean true"),
    "wheel-base-zero": (("wheel_base = 0.4 ", "wheel_base = 0.0 "), "robot.wheel_base: expected a positive number"),
    "wheel-base-huge": (("wheel_base = 0.4 ", "wheel_base = 1e9 "), "robot.wheel_base: expected numbers within +-1e6"),
    "speed-negative": (("max_wheel_speed = 3.0 ", "max_wheel_speed = -3.0 "), "robot.max_wheel_speed: expected a positive number"),
    "footprint-strings": (("footprint = [[-0.25, -0.25]", 'footprint = [["-0.25", -0.25]'), "robot.footprint: expected numbers"),
    "footprint-outside-origin": (("footprint = [[-0.25, -0.25], [0.3, -0.25], [0.35, 0.0], [0.3, 0.25], [-0.25, 0.25]]",
                                  "footprint = [[1.0, 1.0], [2.0, 1.0], [2.0, 2.0], [1.0, 2.0]]"), "robot.footprint: expected a polygon containing the reference point"),
    "footprint-concave": (("footprint = [[-0.25, -0.25], [0.3, -0.25], [0.35, 0.0], [0.3, 0.25], [-0.25, 0.25]]",
                           "footprint = [[-0.25, -0.25], [0.3, -0.25], [0.0, 0.0], [0.3, 0.25], [-0.25, 0.25]]"), "robot.footprint"),
    "start-two": (("start = [0.0, 0.0, 0.0]", "start = [0.0, 0.0]"), "robot.start: expected [x, y, theta], got 2 numbers"),
    "start-string": (("start = [0.0, 0.0, 0.0]", 'start = [0.0, "0", 0.0]'), "robot.start: expected [x, y, theta]"),
    "goal-inf": (("goal = [3.2, 1.3]", "goal = [3.2, inf]"), "robot.goal position: expected finite numbers"),
    "goal-in-table": (("goal = [3.2, 1.3]", "goal = [2.3, 1.2]"), "scenario 'room': goal is invalid: at (2.3, 1.2) the footprint collides at every heading"),
    "room-extra-key": (("wheel_base = 0.4 ", "wheel_base = 0.4\nmass = 3\n"), "robot: unknown keys for kind 'diff_drive': mass"),
    "room-ws-huge": (("workspace = [0.0, 0.0, 5.0, 3.0]", "workspace = [0.0, 0.0, 1e308, 3.0]"), "workspace: expected numbers within +-1e6"),
}

ENV_CASES = {
    "word": ("0.0 0.0 2.0 1.5 0\n2.63 two 0.45 0.30 0.3\n", "e.env:2: column 'y': expected a decimal number, got 'two'"),
    "nan": ("0.0 0.0 2.0 1.5 0\n2.63 0.71 nan 0.30 0.3\n", "e.env:2: column 'extent_x': expected a finite number"),
    "inf": ("0.0 0.0 2.0 1.5 0\n2.63 0.71 0.45 0.30 -inf\n", "e.env:2: column 'orientation': expected a finite number"),
    "hex": ("0.0 0.0 2.0 1.5 0\n0x10 0.71 0.45 0.30 0.3\n", "e.env:2: column 'x': expected a decimal number, got '0x10'"),
    "underscore": ("0.0 0.0 2.0 1.5 0\n1_0 0.71 0.45 0.30 0.3\n", "e.env:2: column 'x': expected a decimal number, got '1_0'"),
    "huge": ("0.0 0.0 2.0 1.5 0\n2e7 0.71 0.45 0.30 0.3\n", "e.env:2: column 'x': expected numbers within +-1e6"),
    "negative-length": ("0.0 0.0 -2.0 1.5 0\n", "e.env:1: column 'length_j12': expected a positive number"),
    "columns": ("0.0 0.0 2.0 1.5 0\n2.63 0.71 0.45 0.30\n", "e.env:2: expected 5 numbers (x y extent_x extent_y orientation), got 4"),
    "robot-fifth": ("0.0 0.0 2.0 1.5 1\n", "e.env:1: column 5: expected 0 on the robot line"),
    "empty": ("# nothing\n\n", "e.env: empty file"),
    "unit": ("# orientation: gradians\n0.0 0.0 2.0 1.5 0\n", "e.env:1: orientation unit: expected 'degrees' or 'radians'"),
}

WORLD_CASES = {
    "bounds-count": ("bounds 0 0 20\nstart 1 5\ngoal 19 5\n", "w.world:1: bounds: expected 4 numbers, got 3"),
    "bounds-nan": ("bounds 0 0 nan 10\nstart 1 5\ngoal 19 5\n", "w.world:1: bounds: expected a finite number"),
    "bounds-1e12": ("bounds -1e12 -1e12 1e12 1e12\nstart 1 5\ngoal 19 5\n", "w.world:1: bounds: expected numbers within +-1e6"),
    "bounds-inverted": ("bounds 20 0 0 10\nstart 1 5\ngoal 19 5\n", "w.world:1: bounds"),
    "start-word": ("bounds 0 0 20 10\nstart one 5\ngoal 19 5\n", "w.world:2: start: expected a decimal number, got 'one'"),
    "start-outside": ("bounds 0 0 20 10\nstart 30 5\ngoal 19 5\n", "w.world:2: start: [30.0, 5.0] lies outside the bounds"),
    "start-inside": (WORLD.replace("start 1 5", "start 5 5"), "w.world:2: start: [5.0, 5.0] lies inside w.world:4: polygon 'block'"),
    "start-on-edge": (WORLD.replace("start 1 5", "start 4 5"), "w.world:2: start: [4.0, 5.0] lies on the boundary of w.world:4: polygon 'block'"),
    "goal-missing": ("bounds 0 0 20 10\nstart 1 5\n", "w.world: goal: missing"),
    "goal-twice": (WORLD + "goal 18 5\n", "w.world:5: goal: already given on line 3"),
    "odd": (WORLD + "polygon odd 10 1 12 1 11\n", "w.world:5: polygon 'odd': expected x y pairs"),
    "bowtie": (WORLD + "polygon bow 10 1 12 3 12 1 10 3\n", "w.world:5: polygon 'bow' outer boundary: not simple"),
    "two-vertices": (WORLD + "polygon line 10 1 12 3\n", "w.world:5: polygon 'line' outer boundary: expected at least 3 vertices"),
    "name-twice": (WORLD + "polygon block 10 1 12 1 11 3\n", "w.world:5: polygon 'block': name already used on line 4"),
    "hole-unknown": (WORLD + "hole ring 10 1 12 1 11 3\n", "w.world:5: hole 'ring': no earlier polygon named 'ring'"),
    "hole-outside": (WORLD + "hole block 10 1 12 1 11 3\n", "w.world:4: polygon 'block' hole 0: expected a hole strictly inside"),
    "keyword": (WORLD + "circle 10 5 1\n", "w.world:5: unknown keyword 'circle'"),
    "overlap": (WORLD + "polygon over 6 4 9 4 9 6\n", "w.world:5: polygon 'over': overlaps or touches w.world:4: polygon 'block'"),
    "outside-bounds": (WORLD + "polygon far 30 1 32 1 31 3\n", "w.world:5: polygon 'far': expected all vertices inside the bounds"),
    "no-name": (WORLD + "polygon\n", "w.world:5: polygon: expected a name and vertices"),
}

FILE_KINDS = {
    # command line with {f} for the file -> (file suffix, what the message calls the file)
    "plan": (["plan", "--scenario", "{f}"], ".toml", "scenario file"),
    "bench": (["bench", "--scenarios", "{f}", "--seeds", "1", "--out", "{out}"], ".toml", "scenario file"),
    "ddrive": (["ddrive", "--scenario", "{f}", "--out", "{out}"], ".toml", "scenario file"),
    "cspace": (["cspace", "{f}"], ".env", "environment file"),
    "bug": (["bug", "--world", "{f}", "--algorithm", "bug1", "--out", "{out}"], ".world", "world file"),
}

SPECIAL_FILES = {
    # the file a hostile user names -> the message, with {a} for "a scenario file", "an environment file", ...
    "directory": "is a directory, expected {a}",
    "dev-zero": "/dev/zero: is a character device, expected {a}",
    "fifo": "is a FIFO, expected {a}",
    "oversized": "17.0 MiB is larger than the 16.0 MiB limit of {a}",
    "not-utf8": "not UTF-8 text (byte 2 is 0xff), expected {a}",
    "missing": "no such {what}",
}


FLAG_CASES = [
    (["plan", "--scenario", "empty", "--time", "0"], "--time"),
    (["plan", "--scenario", "empty", "--time", "-1"], "--time"),
    (["plan", "--scenario", "empty", "--time", "nan"], "--time"),
    (["plan", "--scenario", "empty", "--time", "inf"], "--time"),
    (["plan", "--scenario", "empty", "--time", "1e5"], "--time: a 100000 s planning budget is"),
    (["plan", "--scenario", "empty", "--time", "1e10", "--force"], "--time: expected a positive number of seconds, at most 1,000,000"),
    (["ddrive", "--planner", "rrt", "--time", "1e10", "--force"], "--time: expected a positive number of seconds, at most 1,000,000"),
    (["ddrive", "--res", "0.25", "--time", "nan", "--json"], "--time: expected a positive number of seconds"),  # the grid too
    (["ddrive", "--res", "1e-300"], "--res: a "),  # an estimate, not an OverflowError
    (["plan", "--scenario", "empty", "--planner", "bogus"], "--planner: unknown planner 'bogus'"),
    (["plan", "--scenario", "empty", "--seed", "-1"], "--seed"),
    (["plan", "--scenario", "empty", "--seed", "4294967296"], "--seed"),
    (["plan", "--scenario", "nowhere"], "--scenario: 'nowhere' is neither a built-in scenario"),
    (["plan", "--scenario", "empty", "--serve", "--port", "0"], "--port"),
    (["plan", "--scenario", "empty", "--serve", "--port", "70000"], "--port"),
    (["bench", "--seeds", "0", "--out", "{out}"], "--seeds: expected a positive number of runs"),
    (["bench", "--seeds", "-4", "--out", "{out}"], "--seeds"),
    (["bench", "--seeds", "1000000000", "--out", "{out}"], "--seeds: 20,000,000,000 runs"),
    (["bench", "--seeds", "10000", "--out", "{out}"], "--seeds: 200,000 runs"),
    (["bench", "--time", "0", "--out", "{out}"], "--time"),
    (["bench", "--time", "nan", "--out", "{out}"], "--time"),
    (["bench", "--time", "-2", "--out", "{out}"], "--time"),
    (["bench", "--jobs", "0", "--out", "{out}"], "--jobs"),
    (["bench", "--jobs", "-3", "--out", "{out}"], "--jobs"),
    (["bench", "--planners", "bogus", "--out", "{out}"], "--planners: unknown planner 'bogus'"),
    (["bench", "--planners", "prm+fast", "--out", "{out}"], "--planners: unknown option '+fast'"),
    (["bench", "--planners", "rrtconnect[range=abc]", "--out", "{out}"], "--planners rrtconnect[range=abc]: param range: expected a number"),
    (["bench", "--planners", "rrtconnect[range=0.3,range=0.5]", "--out", "{out}"], "range: given twice (0.3 and 0.5); give it once"),
    (["bench", "--dask", "bogus", "--seeds", "1", "--out", "{out}"], "--dask: cannot connect to a Dask scheduler at 'bogus'"),
    (["bench", "--scenarios", "nowhere", "--out", "{out}"], "--scenarios: 'nowhere' is neither a built-in scenario"),
    (["bench", "--demo", "--seeds", "3", "--out", "{out}"], "--demo"),
    (["bench", "--scaling", "--scenarios", "empty", "--out", "{out}"], "--scaling"),
    (["bench", "--scaling", "--max-disks", "1", "--out", "{out}"], "--max-disks"),
    (["bench", "--scaling", "--max-disks", "1000000", "--out", "{out}"], "--max-disks: expected at most 100, the largest fleet"),
    (["bench", "--dask-dashboard", "--out", "{out}"], "--dask-dashboard: only with --dask local"),
    (["bench", "--out", "{file}"], "--out"),
    (["plan", "--scenario", "empty", "--out", "/proc/motionlab-out"], "--out: cannot create /proc/motionlab-out"),
    (["plan", "--scenario", "empty", "--view", "/proc/motionlab.html"], "--view: cannot create /proc/motionlab.html"),
    (["ddrive", "--out", "/proc/motionlab-out"], "--out: cannot create /proc/motionlab-out"),
    (["traffic", "--n", "0", "--steps", "3", "--out", "{out}"], "--n: expected a positive number of vehicles"),
    (["traffic", "--n", "-5", "--steps", "3", "--out", "{out}"], "--n"),
    (["traffic", "--n", "5", "--steps", "0", "--out", "{out}"], "--steps: expected a positive number of steps"),
    (["traffic", "--n", "5", "--steps", "2", "--seed", "-1", "--out", "{out}"], "--seed"),
    (["traffic", "--n", "5", "--steps", "2", "--d", "0", "--out", "{out}"], "--d"),
    (["traffic", "--n", "5", "--steps", "2", "--d", "-1", "--out", "{out}"], "--d"),
    (["traffic", "--n", "5", "--steps", "2", "--d", "nan", "--out", "{out}"], "--d"),
    (["traffic", "--n", "10000000", "--steps", "10", "--out", "{out}"], "--n: 10,000,000 vehicles needs"),
    (["traffic", "--n", "100", "--steps", "100000000", "--out", "{out}"], "--steps: 100,000,000 steps"),
    (["cspace", "{env}", "--res", "abc"], "--res"),
    (["cspace", "{env}", "--res", "1"], "--res"),
    (["cspace", "{env}", "--res", "0"], "--res"),
    (["cspace", "{env}", "--res", "5,5"], "--res"),
    (["cspace", "{env}", "--res", "5,5,5,5"], "--res"),
    (["cspace", "{env}", "--res", "-3"], "--res"),
    (["cspace", "{env}", "--res", "5000"], "--res: a 5,000 x 5,000 x 5,000 grid needs"),
    (["cspace", "{env}", "--res", "8", "--connect", "0,1", "1,2,3"], "--connect Q1"),
    (["cspace", "{env}", "--res", "8", "--connect", "0,1,2", "a,b,c"], "--connect Q2"),
    (["cspace", "{env}", "--res", "8", "--connect", "0,1,nan", "1,2,3"], "--connect Q1"),
    (["ddrive", "--res", "0"], "--res"),
    (["ddrive", "--res", "-0.1"], "--res"),
    (["ddrive", "--res", "nan"], "--res"),
    (["ddrive", "--res", "0.0001"], "--res: a 50,002 x 30,002 x 8 lattice needs"),
    (["ddrive", "--headings", "5"], "--headings"),
    (["ddrive", "--planner", "bogus"], "--planner: expected grid, one of"),
    (["ddrive", "--planner", "rrtconnect", "--time", "0"], "--time"),
    (["ddrive", "--planner", "rrtconnect", "--time", "86400"], "--time: a 86400 s planning budget"),
    (["ddrive", "--planner", "rrtconnect", "--seed", "-2"], "--seed"),
    (["ddrive", "--wheel-speed", "0"], "--wheel-speed"),
    (["ddrive", "--wheel-speed", "-1"], "--wheel-speed"),
    (["ddrive", "--scenario", "{scenario}"], "robot.kind: expected 'diff_drive'"),
    (["bug", "--world", "nowhere", "--algorithm", "bug1"], "--world: unknown 'nowhere'"),
    (["bug", "--world", "open", "--algorithm", "bug1", "--out", "{file}"], "--out"),
    (["cobstacle", "disk", "--radius", "0", "--out", "{out}"], "--radius"),
    (["cobstacle", "disk", "--radius", "-1", "--out", "{out}"], "--radius"),
    (["cobstacle", "disk", "--radius", "nan", "--out", "{out}"], "--radius"),
    (["cobstacle", "disk", "--radius", "1e9", "--out", "{out}"], "--radius"),
    (["cobstacle", "disk", "--polygon", "0,0,1", "--out", "{out}"], "--polygon: expected 'x,y' pairs"),
    (["cobstacle", "disk", "--polygon", "0,0 1,x 0,1", "--out", "{out}"], "--polygon: expected a decimal number, got 'x'"),
    (["cobstacle", "disk", "--polygon", "0,0 nan,1 0,1", "--out", "{out}"], "--polygon: expected a finite number"),
    (["cobstacle", "disk", "--polygon", "0,0 1e7,0 0,1", "--out", "{out}"], "--polygon: expected numbers within +-1e6"),
    (["cobstacle", "disk", "--polygon", "0,0 2,2 2,0 0,2", "--out", "{out}"], "--polygon: not simple"),
    (["cobstacle", "disk", "--polygon", "0,0 1,1", "--out", "{out}"], "--polygon: expected at least 3 vertices"),
    (["cobstacle", "disk", "--polygon", "", "--out", "{out}"], "--polygon"),
    (["cobstacle", "disk", "--query", "1,1 2", "--out", "{out}"], "--query"),
    (["cobstacle", "disk", "--out", "{file}"], "--out"),
    (["cobstacle", "polygon", "--obstacle", "0,0 2,0 1,0.2 2,2 0,2", "--out", "{out}"], "--obstacle"),
    (["cobstacle", "polygon", "--robot", "0,0 1,1 2,2", "--out", "{out}"], "--robot"),
    (["cobstacle", "polygon", "--robot", "0,0 2,2 2,0 0,2", "--out", "{out}"], "--robot: not simple"),
    (["cobstacle", "rotating-disk", "--counts", "1", "5", "5", "--out", "{out}"], "--counts: expected integers >= 2"),
    (["cobstacle", "rotating-disk", "--counts", "1000", "1000", "1000", "--out", "{out}"], "--counts"),
    (["cobstacle", "rotating-disk", "--radius", "-2", "--out", "{out}"], "--radius"),
    (["cobstacle", "pr", "--counts", "0", "10", "--out", "{out}"], "--counts: expected integers >= 2"),
    (["cobstacle", "pr", "--counts", "100000", "100000", "--out", "{out}"], "--counts: a 100,000 x 100,000 grid needs"),
    (["cobstacle", "pr", "--obstacle", "5,3 9,3", "--out", "{out}"], "--obstacle"),
    (["cobstacle", "sampled", "--counts", "1000", "1000", "1000", "--out", "{out}"], "--counts"),
    (["cobstacle", "sampled", "--counts", "5", "-5", "5", "--out", "{out}"], "--counts: expected integers >= 2"),
    (["cobstacle", "sampled", "--robot", "0,0 2,2 2,0 0,2", "--out", "{out}"], "--robot: not simple"),
    (["cobstacle", "sampled", "--obstacle", "2,2 5,2 5,inf", "--out", "{out}"], "--obstacle: expected a finite number"),
]


def _file_cases() -> list[tuple[str, list[str], str]]:
    cases = []
    for name, (edit, expected) in SCENARIO_CASES.items():
        cases.append((f"scenario-{name}", ["plan", "--scenario", "{dir}/" + f"s-{name}.toml"], f"s-{name}.toml: {expected}"))
    for name in ("ws-strings", "radii-bool", "kind-unknown", "start-collides", "radii-5000-deep"):
        edit, expected = SCENARIO_CASES[name]
        cases.append((f"bench-{name}", ["bench", "--scenarios", "{dir}/" + f"s-{name}.toml", "--seeds", "1", "--out", "{out}"], f"s-{name}.toml: {expected}"))
    for name, (edit, expected) in ROOM_CASES.items():
        cases.append((f"room-{name}", ["ddrive", "--scenario", "{dir}/" + f"r-{name}.toml", "--out", "{out}"], f"r-{name}.toml: {expected}"))
    for name, (_, expected) in ENV_CASES.items():
        cases.append((f"env-{name}", ["cspace", "{dir}/" + f"e-{name}/e.env", "--res", "8"], expected))
    for name, (_, expected) in WORLD_CASES.items():
        cases.append((f"world-{name}", ["bug", "--world", "{dir}/" + f"w-{name}/w.world", "--algorithm", "bug2", "--out", "{out}"], expected))
    for command, (argv, suffix, what) in FILE_KINDS.items():
        for special, expected in SPECIAL_FILES.items():
            path = "/dev/zero" if special == "dev-zero" else "{dir}/" + f"{special}{suffix}"
            message = expected.format(a=("an " if what[0] in "aeiou" else "a ") + what, what=what)
            cases.append((f"{command}-{special}", [w.replace("{f}", path) for w in argv], message))
    return cases


CASES = _file_cases() + [(f"{argv[0]}-{n}", argv, expected) for n, (argv, expected) in enumerate(FLAG_CASES)]


def test_the_matrix_is_large() -> None:
    assert len(CASES) >= 150 and len({name for name, _, _ in CASES}) == len(CASES)


@pytest.fixture(scope="module")
def files(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """Every file the cases name."""
    root = tmp_path_factory.mktemp("bad")
    for name, ((old, new), _) in SCENARIO_CASES.items():
        (root / f"s-{name}.toml").write_text(_edit(SCENARIO, old, new), encoding="utf-8")
    for name, ((old, new), _) in ROOM_CASES.items():
        (root / f"r-{name}.toml").write_text(_edit(ROOM, old, new), encoding="utf-8")
    for prefix, table, file in (("e", ENV_CASES, "e.env"), ("w", WORLD_CASES, "w.world")):
        for name, (text, _) in table.items():
            (root / f"{prefix}-{name}").mkdir()
            (root / f"{prefix}-{name}" / file).write_text(text, encoding="utf-8")
    for suffix in (".toml", ".env", ".world"):
        (root / f"directory{suffix}").mkdir()
        os.mkfifo(root / f"fifo{suffix}")
        with (root / f"oversized{suffix}").open("wb") as handle:
            handle.truncate(17 * 2**20)
        (root / f"not-utf8{suffix}").write_bytes(b"# \xff\xfe\n")
    (root / "valid.env").write_text(ENV, encoding="utf-8")
    (root / "disks.toml").write_text(SCENARIO, encoding="utf-8")
    (root / "a-file").write_text("not a directory\n", encoding="utf-8")
    return root


@pytest.mark.parametrize(("name", "argv", "expected"), CASES, ids=[name for name, _, _ in CASES])
def test_bad_input_is_one_line_naming_the_field(files: Path, tmp_path: Path, capsys, name: str, argv: list[str], expected: str) -> None:
    values = {"{dir}": str(files), "{out}": str(tmp_path / "out"), "{file}": str(files / "a-file"),
              "{env}": str(files / "valid.env"), "{scenario}": str(files / "disks.toml")}
    words = []
    for word in argv:
        for key, value in values.items():
            word = word.replace(key, value)
        words.append(word)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        for hidden in (DeprecationWarning, PendingDeprecationWarning):  # Python does not show these to users
            warnings.simplefilter("ignore", hidden)
        status = main(words)
    err = capsys.readouterr().err
    assert status == 2, err
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith(f"motionlab {words[0]}: error: ")
    assert expected in lines[0], lines[0]
    assert "Traceback" not in err
    assert [str(w.message) for w in caught] == []
