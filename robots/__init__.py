"""Robot models: kinematics, footprint geometry, joint bounds. One robot per module."""

from robots.disk_fleet import DiskFleet

__all__ = ["DiskFleet"]
