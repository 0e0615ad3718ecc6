"""Names the stages accept, kept free of heavy imports so the CLI can offer them in ``--help``."""

#: principal-axis names, in the ascending order of the moments
PRINCIPAL_NAMES = ("min", "intermediate", "max")
#: spin axes: principal axes by moment, or the part's own axes
AXES = PRINCIPAL_NAMES + ("x", "y", "z")


def __getattr__(name: str):
    if name == "METHODS":  # the dynamics methods' names, from their registry (import-light)
        from .dynamics.methods import METHODS

        return tuple(METHODS)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
