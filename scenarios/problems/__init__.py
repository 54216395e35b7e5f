"""Scenario files and the robot-kind registry: the TOML format, the benchmark's canonical JSON, the catalog of names, and plan()."""
