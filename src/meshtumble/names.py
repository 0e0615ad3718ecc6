"""Names the stages accept, and the defaults the CLI shows, kept free of heavy imports so the CLI
can offer them in ``--help``."""

#: principal-axis names, in the ascending order of the moments
PRINCIPAL_NAMES = ("min", "intermediate", "max")
#: spin axes: principal axes by moment, or the part's own axes
AXES = PRINCIPAL_NAMES + ("x", "y", "z")
#: default relative and absolute tolerances of the DOP853 integrator (``--rtol``)
DOP853_RTOL, DOP853_ATOL = 1e-12, 1e-14


def __getattr__(name: str):
    if name == "METHODS":  # the dynamics methods' names, from their registry (import-light)
        from .dynamics.methods import METHODS

        return tuple(METHODS)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
