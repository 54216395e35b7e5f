"""C-spaces as plain Python and numpy: the protocol planners use, its topology description, and the robots' C-spaces.

Nothing here imports OMPL: ``motionlab.planning.ompl`` builds OMPL state
spaces and adapters from these objects.
"""
