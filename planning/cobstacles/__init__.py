"""C-space obstacles on grids: the shared grid type, the rotating disk, the PR arm, any polygon robot, the differential drive."""
