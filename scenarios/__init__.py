"""Named problems, file loaders, benchmark scripts, the CLI and the meshcat viewer."""
