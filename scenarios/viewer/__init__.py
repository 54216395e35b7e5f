"""The meshcat viewer engine, plain data only: scene, recorder, live server, meshes, palette, path resampling.

It draws shapes, arrays and meshes it is given and imports neither
``motionlab.planning`` nor ``motionlab.robots``; each domain's ``scene.py`` turns its own
results into those plain arrays.
"""
