"""Robot models: kinematics, footprint geometry, joint bounds. One robot per module."""

from motionlab.robots.diff_drive import DiffDrive
from motionlab.robots.disk_fleet import DiskFleet
from motionlab.robots.gripper import Gripper
from motionlab.robots.pr_arm import PRArm

__all__ = ["DiffDrive", "DiskFleet", "Gripper", "PRArm"]
