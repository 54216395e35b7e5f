"""The 3-link gripper: environment files, figures, the viewer scene and the grid-vs-fcl benchmark."""
