"""B-rep CAD files through OpenCASCADE: STEP, IGES and BREP read exactly, the optional extra
``meshtumble[cad]``.

A CAD file carries the exact surfaces of its solids, so its mass properties need no tessellation:
OpenCASCADE's ``BRepGProp`` integrates the B-rep (adaptive Gauss quadrature on each face, to a
stated relative tolerance). The tessellation (``BRepMesh``, at a stated linear and angular
deflection) is made only for what needs a mesh (recording, video, exports) and for the checks a
mesh gets; its error against the B-rep is reported per quantity.

================== ==================================================================================
module             job
================== ==================================================================================
:mod:`.ocp`        the OpenCASCADE import (a one-line refusal naming the install command without
                   it), its console silenced, locations as matrices
:mod:`.read`       a file to its parts: the XCAF product structure of STEP and IGES (names,
                   placements, colors), its declared length unit
:mod:`.solids`     a part's solids checked (open shells refused, closed ones made solids,
                   inverted ones turned) and integrated: a :class:`~meshtumble.core.brep.BrepSummary`
:mod:`.tessellate` a part's solids as a triangle soup at a deflection
:mod:`.write`      a shape written as STEP
:mod:`.t_handle`   the built-in T-handle as a B-rep (two cylinders fused)
================== ==================================================================================

Importing this package does not import OpenCASCADE (``meshtumble --help`` and the mesh-only path
never pay for it); its modules import it when a CAD file is read or written. Lengths inside
OpenCASCADE are millimetres (its session unit, and the scale its tolerances, 1e-7, are made for);
the readers convert to the file's unit, the stages to metres.
"""

from __future__ import annotations

import importlib.util
import sys

#: suffix → format name, for every CAD format read through OpenCASCADE
CAD_FORMATS = {".step": "STEP", ".stp": "STEP", ".iges": "IGES", ".igs": "IGES", ".brep": "BREP"}

#: what installs CAD support
INSTALL = "pip install 'meshtumble[cad]'"

#: relative tolerance asked of BRepGProp's adaptive integration (per face, on the volume). Its own
#: estimate of the error reached judges the volume only; the moments converge more slowly (measured,
#: Ixy/Ixx of a cylinder, exactly 0 by symmetry, from an Onshape STEP file: 5e-6 at 1e-9, 4e-9 at
#: 1e-12, 8e-11 at 1e-14; the fused T-handle's moments 3.7e-9, 5e-13 and 5e-13 off the closed form),
#: and 1e-14 costs hardly more than 1e-12 (a 225-face plate: 0.29 s against 0.26 s)
DEFAULT_TOLERANCE = 1e-14

#: default linear deflection of the tessellation, as a fraction of the bounding-box diagonal
DEFAULT_RELATIVE_DEFLECTION = 1e-4
#: default angular deflection of the tessellation, rad (about 63 facets around a circle)
DEFAULT_ANGULAR_DEFLECTION = 0.1


#: the finest linear deflection, as a fraction of the bounding-box diagonal, and the finest angular
#: one (rad): finer, the facets of one round face alone would run to millions (a sphere at 1e-6 of
#: its diameter is already ~2e6 triangles), and no mass property depends on it
FINEST_RELATIVE_DEFLECTION = 1e-6
FINEST_ANGULAR_DEFLECTION = 0.5 * 3.141592653589793 / 180

#: most B-rep faces a file may hold, refused before any is integrated or meshed: the integration
#: costs about 1-3 ms a face here (a 906-face plate: 1-3 s), so this bounds it to minutes
MAX_FACES = 250_000


#: peak memory of reading a CAD file, per byte of the file, with a margin: OpenCASCADE's STEP model
#: and shapes take 13-21 times the file (measured by a hostile try-out: 648 MB for a 30 MB STEP file,
#: 2.0 GB for 150 MB); refused before it is read when that would not fit
CAD_BYTES_PER_FILE_BYTE = 25


def available() -> bool:
    """Whether OpenCASCADE's Python binding (``OCP``) can be imported, without importing it."""
    if "OCP" in sys.modules:
        return sys.modules["OCP"] is not None
    try:
        return importlib.util.find_spec("OCP") is not None
    except (ImportError, ValueError):
        return False
