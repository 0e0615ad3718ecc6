"""What a caller asks of the stages, typed once at the edge (the CLI builds these from argparse).

No stage sees an ``argparse.Namespace``: a command turns its arguments into these requests (and
into :class:`meshtumble.options.RunOptions` and :class:`meshtumble.materials.Material`) and calls
one stage entry point. Import-light: no numpy here.
"""

from __future__ import annotations

from dataclasses import dataclass

#: the part when none is named: the article's built-in T-handle (a name of meshtumble.shapes.SHAPES)
DEFAULT_PART = "t-handle"

#: the spin axes of the article's study (``meshtumble tumble``), in the order it runs them
STUDY_AXES = ("min", "max", "intermediate")
#: the article's material, which the study uses unless told otherwise and which the shipped
#: Inventor values of a built-in shape are for
STUDY_MATERIAL = "titanium"


@dataclass(frozen=True)
class Deflection:
    """How finely a B-rep file (STEP, IGES, BREP) is tessellated (``--deflection``).

    Attributes
    ----------
    linear : float or None
        Largest distance of a facet from the surface it stands for, m; None: a fraction of the
        part's bounding-box diagonal (:data:`meshtumble.cad.DEFAULT_RELATIVE_DEFLECTION`).
    angular : float or None
        Largest angle between the normals of neighbouring facets, rad; None: the default
        (:data:`meshtumble.cad.DEFAULT_ANGULAR_DEFLECTION`).
    """

    linear: float | None = None
    angular: float | None = None


#: the options that give a surface that is not a clean solid its mass properties, by method name
#: (:attr:`SurfaceMethod.method`, the ``--json`` ``method``); one at most per part
SURFACE_OPTIONS = {"hull": "--hull", "shell": "--shell", "filled": "--fill-holes", "winding": "--solid winding"}


@dataclass(frozen=True)
class SurfaceMethod:
    """How a surface that is not a clean solid gets mass properties (``--hull``, ``--shell``,
    ``--fill-holes``; :data:`meshtumble.geometry.surfaces.SURFACE_METHODS` does each).

    Attributes
    ----------
    method : str
        A key of :data:`SURFACE_OPTIONS`: ``"hull"`` (the convex hull's solid), ``"shell"`` (a
        thin wall on the surface), ``"filled"`` (its holes closed), ``"winding"`` (where its
        generalized winding number's magnitude is at least ½, ``--solid winding``).
    thickness : float or None
        The wall's thickness of ``"shell"``, m.
    max_hole : float or None
        ``"filled"``: the largest rim (its bounding box's diagonal, m) of a hole that is closed;
        None: :data:`meshtumble.geometry.surfaces.DEFAULT_HOLE_FRACTION` of the part's diagonal.
    """

    method: str
    thickness: float | None = None
    max_hole: float | None = None

    @property
    def option(self) -> str:
        """The command-line option that asks for it (``--hull``...)."""
        return SURFACE_OPTIONS[self.method]


@dataclass(frozen=True)
class PartSpec:
    """Which part to load, and how (:func:`meshtumble.geometry.load_part`'s arguments).

    Attributes
    ----------
    source : str
        A mesh file's path or a built-in shape's name.
    units : str or None
        Length unit of the file; None: the unit the file declares, else
        :data:`meshtumble.units.DEFAULT_UNITS`.
    segments : int or None
        Segments around each cylinder of a built-in shape; None: its default.
    weld_tol : float or None
        Fraction of the bounding-box diagonal within which unpaired edge ends are merged;
        None: the default (:data:`meshtumble.core.tolerances.WELD_TOLERANCE`).
    union : bool
        Take the solid by the winding rules where surfaces cross or bodies overlap (boolean union).
    strict : bool
        Refuse a part whose surfaces cross or whose bodies overlap (``--strict``).
    material_map : str or None
        For a scene file read as an assembly: materials by object name, e.g.
        ``"insert*=steel,*=al6061"`` (globs, the first match wins); None: none.
    deflection : Deflection or None
        Tessellation of a B-rep file; None: the defaults (refused for other parts).
    surface : SurfaceMethod or None
        How a surface that is not a clean solid gets mass properties; None: as it is (an open
        surface refused).
    """

    source: str = DEFAULT_PART
    units: str | None = None
    segments: int | None = None
    weld_tol: float | None = None
    union: bool = False
    strict: bool = False
    material_map: str | None = None
    deflection: Deflection | None = None
    surface: SurfaceMethod | None = None


@dataclass(frozen=True)
class ReferenceSpec:
    """Where else to take the inertia (``analyze --about``, ``--frame``, ``--axis-line``).

    Lengths in the part's (or assembly's) own length unit, as the user gives them; the stage
    converts them to metres once the part is loaded (:func:`meshtumble.massprops.reference_for`).

    Attributes
    ----------
    about : tuple of 3 float or None
        A point X, Y, Z in part coordinates: the tensor about it.
    frame_deg : tuple of 3 float or None
        Rx, Ry, Rz, degrees (R = Rz·Ry·Rx about the fixed part axes): every tensor is expressed
        in the frame whose axes are R's columns.
    axis_line : tuple of 6 float or None
        PX, PY, PZ, DX, DY, DZ: a point of the line (part coordinates) and its direction (non-zero,
        part axes): the moment of inertia about that line.
    """

    about: tuple[float, ...] | None = None
    frame_deg: tuple[float, ...] | None = None
    axis_line: tuple[float, ...] | None = None


def is_assembly_file(source) -> bool:
    """Whether ``source`` (a path) names an assembly TOML, by its suffix ``.toml`` (any case)."""
    import os

    return os.fspath(source).lower().endswith(".toml")


#: formats the plots can be written in, the default first
PLOT_FORMATS = ("png", "jpg")
#: who renders ``tumble.mp4`` (``--renderer``), the default first: matplotlib
#: (:mod:`meshtumble.video`) or Blender's Workbench (:mod:`meshtumble.blender`)
RENDERERS = ("matplotlib", "blender")


@dataclass(frozen=True)
class OutputSpec:
    """Where and what a run writes.

    Attributes
    ----------
    folder : str
        The folder in which the run folder is made.
    record : bool
        Write the Rerun recording ``tumble.rrd``.
    video : bool
        Render ``tumble.mp4``.
    plot_format : str
        Format of the plots, one of :data:`PLOT_FORMATS`.
    gltf : bool
        Write the animated glTF ``tumble.glb``.
    renderer : str
        Who renders the video, one of :data:`RENDERERS`.
    """

    folder: str = "outputs"
    record: bool = True
    video: bool = False
    plot_format: str = PLOT_FORMATS[0]
    gltf: bool = True
    renderer: str = RENDERERS[0]
