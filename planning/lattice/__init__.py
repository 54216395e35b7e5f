"""Differential-drive planning without OMPL: the SE(2) lattice search, and the wheel commands that execute a turn-drive-turn path."""
