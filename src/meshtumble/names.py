"""Names the stages accept, kept free of heavy imports so the CLI can offer them in ``--help``."""

#: integration methods of the dynamics stage
METHODS = ("exact", "splitting", "rk4", "dop853", "euler")
#: spin axes: principal axes by moment, or the part's own axes
AXES = ("min", "intermediate", "max", "x", "y", "z")
