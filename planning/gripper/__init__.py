"""The 3-link gripper's C-space: the chain-structured grid, its python-fcl oracle, the free-space surface and the components on the 3-torus."""
