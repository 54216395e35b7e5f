"""N-disk fleets: the built-in scenarios, random problems, the viewer scene, and the checker benchmarks."""
