"""Highway traffic: the simulation, its figures and GIF, the viewer scene and the broadphase benchmark."""
