"""Robot models: kinematics, footprint geometry, joint bounds. One robot per module."""

from robots.diff_drive import DiffDrive
from robots.disk_fleet import DiskFleet
from robots.gripper import Gripper
from robots.pr_arm import PRArm

__all__ = ["DiffDrive", "DiskFleet", "Gripper", "PRArm"]
