"""Names the stages accept, kept free of heavy imports so the CLI can offer them in ``--help``."""

#: integration methods of the dynamics stage
METHODS = ("exact", "splitting", "rk4", "dop853", "euler")
#: principal-axis names, in the ascending order of the moments
PRINCIPAL_NAMES = ("min", "intermediate", "max")
#: spin axes: principal axes by moment, or the part's own axes
AXES = PRINCIPAL_NAMES + ("x", "y", "z")
