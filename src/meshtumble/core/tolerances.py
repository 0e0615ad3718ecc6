"""Default tolerances of the core's numerics, import-light (no numpy): the stages use them as their
defaults, the command line shows them in ``--help``.

- :data:`DOP853_RTOL`, :data:`DOP853_ATOL`: the DOP853 integrator's (:mod:`.integrators`);
- :data:`SYMMETRY_RTOL`: principal moments equal within it make a part axisymmetric or spherical
  (:func:`.inertia.classify_symmetry`; docs/stability.md §4);
- :data:`WELD_TOLERANCE`: the weld's (:mod:`.weld`), a fraction of the part's bounding-box diagonal.
"""

#: default relative and absolute tolerances of the DOP853 integrator (``--rtol``)
DOP853_RTOL, DOP853_ATOL = 1e-12, 1e-14

#: relative tolerance within which principal moments count as equal (``--symmetry-tol``): above
#: the ~1e-8 a tessellation leaves between the equal moments of a torus, rod or cube, below the
#: 1e-4 the default T-handle mesh is within of its exact solid
SYMMETRY_RTOL = 1e-6

#: ends of unpaired edges closer than this fraction of the part's bounding-box diagonal are welded
#: (``--weld-tol``): far above the ~1e-16 relative noise of exporters that write 0 as ±1e-16, far
#: below any real feature or gap
WELD_TOLERANCE = 1e-10
