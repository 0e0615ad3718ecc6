"""Names the stages accept, and the defaults the CLI shows, kept free of heavy imports so the CLI
can offer them in ``--help``."""

#: principal-axis names, in the ascending order of the moments
PRINCIPAL_NAMES = ("min", "intermediate", "max")
#: spin axes: principal axes by moment, or the part's own axes
AXES = PRINCIPAL_NAMES + ("x", "y", "z")
#: the initial spin of a run unless told otherwise, the article's: 4 rad/s about the intermediate
#: axis, 0.1 rad/s about each of the other two (``--axis``, ``--spin``, ``--perturb``)
DEFAULT_AXIS, DEFAULT_SPIN, DEFAULT_PERTURB = "intermediate", 4.0, 0.1
