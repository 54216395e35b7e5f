"""Robot models: kinematics, footprint geometry, joint bounds. One robot per module.

The names below are imported on first use (PEP 562), so importing one robot
module does not load the others.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from motionlab.geometry.lazy import lazy_exports

_EXPORTS = {
    "DiffDrive": "motionlab.robots.diff_drive",
    "DiskFleet": "motionlab.robots.disk_fleet",
    "Gripper": "motionlab.robots.gripper",
    "PRArm": "motionlab.robots.pr_arm",
}

__all__ = sorted(_EXPORTS)

if TYPE_CHECKING:
    from motionlab.robots.diff_drive import DiffDrive
    from motionlab.robots.disk_fleet import DiskFleet
    from motionlab.robots.gripper import Gripper
    from motionlab.robots.pr_arm import PRArm

__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
