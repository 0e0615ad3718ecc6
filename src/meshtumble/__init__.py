"""meshtumble: from a CAD part (mesh or STEP) to its mass properties and its tumbling, torque-free or driven.

The flow is one way, ``cli`` → stages → ``core``:

- ``core/``: pure numeric functions on SI arrays (mass properties, principal frames, the weld and
  bodies, quaternions, the exact rigid-body solution, integrators); no I/O, and no import of
  meshtumble outside ``core/`` (``tests/test_layering.py``; docs/layering.md).
- stages: ``readers`` and ``geometry`` (load and check a part), ``shapes`` (the built-in shapes
  registry), ``materials``, ``units``, ``massprops`` (``analyze_part``), ``compare`` and ``report``
  (Inventor's values, the iProperties-style report), ``dynamics`` (the methods registry, the
  simulation, the torque-free analysis), ``runs`` (``run_part``), ``runconfig`` (what
  ``config.toml`` holds) and ``study`` (``run_study``), ``record`` (the run record), ``writers``
  and ``outputs`` (run folders), ``recording`` and ``video``, ``replay`` (the Rerun viewer),
  ``summaries`` (what a run says in words), ``limits`` (the checks and the memory budget every
  stage applies);
- typed requests at the edge: ``requests`` (``PartSpec``, ``OutputSpec``, the defaults),
  ``options`` (``RunOptions`` and its checks; no stage imports it), ``config`` (an earlier run's
  ``config.toml`` merged with the command line);
- ``cli/``: one module per subcommand; each converts its arguments once and calls one stage.
"""

__version__ = "0.5.0"

#: the entry points of :mod:`meshtumble.api`, imported when first used (``import meshtumble`` stays light)
_API = ("load_part", "analyze")


def __getattr__(name: str):
    if name in _API:
        from . import api

        return getattr(api, name)
    raise AttributeError(f"module 'meshtumble' has no attribute {name!r}")
