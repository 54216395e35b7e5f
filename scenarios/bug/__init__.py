"""Bug algorithms: the .world file format and built-in worlds, figures and the viewer scene."""
