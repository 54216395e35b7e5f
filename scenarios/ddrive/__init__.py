"""The differential drive: the built-in room, figures, the viewer scene and the lattice-vs-OMPL benchmark."""
