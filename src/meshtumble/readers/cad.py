"""CAD files (STEP, IGES, BREP) read through OpenCASCADE (:mod:`meshtumble.cad`): the tessellation
as triangles, and beside it the exact integrals of the B-rep (:attr:`MeshData.brep`).

Registered in :data:`meshtumble.readers.READERS` whether or not OpenCASCADE is installed: without
it, a CAD file is refused in one line naming the command that installs it.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np

from ..errors import MeshtumbleError
from ..units import LENGTH_M
from ._common import MeshData, expanded, finish, finish_pieces

MM = 1e-3  # m per mm
#: the finest linear deflection, mm, whatever the part's size: ten times OpenCASCADE's confusion
#: distance (1e-7 mm, below which BRepMesh raises; a 70 nm sphere's default deflection was under it)
COARSEST_FLOOR = 1e-6


def read_cad_file(
    path: Path, *, deflection=None, union: bool = False, strict: bool = False, instances: bool = False
) -> MeshData:
    """A STEP, IGES or BREP file: its parts tessellated, their exact integrals beside; the work
    done in a child process (:func:`meshtumble.cad.isolate.run_isolated`: a signal stops it at
    once, a crash of OpenCASCADE is a refusal).

    Parameters
    ----------
    path : Path
    deflection : meshtumble.requests.Deflection, optional
        Linear (m) and angular (rad) deflection of the tessellation; either may be None: a linear
        deflection of :data:`~meshtumble.cad.DEFAULT_RELATIVE_DEFLECTION` of the bounding-box
        diagonal, an angular one of :data:`~meshtumble.cad.DEFAULT_ANGULAR_DEFLECTION`.
    union : bool
        Fuse the file's solids, all of them (``--union``: overlapping solids counted once; the
        product structure then gives one part), before integrating.
    strict : bool
        Refuse the file when two of its solids overlap (``--strict``); without it (and without
        ``union``) an overlap is a warning with its volume, in :attr:`BrepSummary.overlap`.
    instances : bool
        A file whose parts are all placements of one product comes back as that product's
        triangles once and its placements (:attr:`MeshData.instances`), not as the whole soup
        (:func:`meshtumble.readers._common.expanded` gives it).

    Returns
    -------
    MeshData
        Triangles in the file's unit (mm for BREP, which declares none); one body per part of the
        product structure (named by product, placed), each with its :class:`BrepSummary` in
        :attr:`MeshData.brep` (one for the whole file when it is one part), in the file's unit.
    """
    from ..cad.isolate import run_isolated

    data = run_isolated(lambda: _read_here(path, deflection, union, strict), str(path))
    return data if instances else expanded(path, data)


def _read_here(path: Path, deflection, union: bool, strict: bool) -> MeshData:
    """:func:`read_cad_file`'s work, in this process: each product checked, integrated and
    tessellated once (:mod:`meshtumble.cad.products`), then placed as often as the file places it."""
    from ..cad.ocp import quiet
    from ..cad.products import check_placed_resolution, placed_box, placed_summary, placed_triangles
    from ..cad.tessellate import tessellate

    cad = _grouped(path, _without_empty_parts(read_cad_checked(path)), union)
    several = len(cad.parts) > 1
    with quiet():
        keys = list(dict.fromkeys(part.key for part in cad.parts))
        first = {key: next(p for p in cad.parts if p.key == key) for key in keys}
        wheres = {key: f"{path} (part {first[key].name!r})" if several else str(path) for key in keys}
        products = {key: _product(first[key], wheres[key], union) for key in keys}
        for part in cad.parts:
            product = products[part.key]
            check_placed_resolution(product.low, product.high, part.placement, wheres[part.key])
        # the deflection is settled, and refused, before any solid is meshed
        boxes = np.array([placed_box(products[p.key].low, products[p.key].high, p.placement) for p in cad.parts])
        size = float(np.linalg.norm(boxes[:, 1].max(axis=0) - boxes[:, 0].min(axis=0)))
        linear_mm, angular = _deflection(path, deflection, size)
        overlapping = [] if union else _overlapping(path, cad.parts, products, strict)
        meshed = {key: tessellate(products[key].checked.compound, linear_mm, angular, wheres[key]) for key in keys}
    unit = cad.unit
    per_unit = 1.0 if unit is None else LENGTH_M[unit] / MM  # mm per file unit
    shared = np.zeros(len(cad.parts))
    for _, part, volume in overlapping:
        shared[part] += volume
    summaries = [
        dataclasses.replace(
            placed_summary(products[p.key].summary, p.placement),
            linear_deflection=linear_mm,
            angular_deflection=angular,
            overlap=float(v),
            untessellated=_untessellated(p.name if several else None, meshed[p.key][2]),
        ).scaled(1.0 / per_unit)
        for p, v in zip(cad.parts, shared)
    ]
    notes = list(cad.warnings)
    if overlapping:
        notes.append(_overlap_note(cad.parts, overlapping, summaries, unit))
    for key in keys:
        said = (*products[key].checked.warnings, *meshed[key][1])
        notes += [f"{first[key].name}: {w}" if several else w for w in said]
    transforms = []
    for part in cad.parts:
        placement = part.placement.copy()
        placement[:3, 3] /= per_unit
        transforms.append(placement)
    colors = tuple(p.color for p in cad.parts)
    if several and len(keys) == 1:  # placements of one product: its triangles once, the copies lazily
        data = finish(path, meshed[keys[0]][0] / per_unit, unit, warnings_=notes)
        names = tuple(p.name for p in cad.parts)
        return dataclasses.replace(
            data, body_names=names, body_transforms=tuple(transforms), brep=tuple(summaries),
            body_colors=colors, instances=np.array(transforms),
        )  # fmt: skip
    pieces = [placed_triangles(meshed[p.key][0], p.placement) / per_unit for p in cad.parts]
    if not several:
        data = finish(path, pieces[0], unit, warnings_=notes)
        return dataclasses.replace(data, brep=(summaries[0],))
    data = finish_pieces(path, pieces, unit, [p.name for p in cad.parts], notes, transforms=transforms)
    return dataclasses.replace(data, brep=tuple(summaries), body_colors=colors)


def _untessellated(part: str | None, missing: str) -> tuple[str, ...]:
    """:attr:`BrepSummary.untessellated` of a part (its name when the file has several) whose
    tessellation lacks ``missing`` (:func:`meshtumble.cad.tessellate.missing_faces`)."""
    if not missing:
        return ()
    return (missing if part is None else f"part {part!r}: {missing}",)


def read_cad_checked(path: Path):
    """:func:`meshtumble.cad.read.read_cad`, and the file refused when its products hold more
    faces than :data:`~meshtumble.cad.MAX_FACES` (each product counted once)."""
    from ..cad import MAX_FACES
    from ..cad.read import read_cad
    from ..cad.solids import count_faces

    cad = read_cad(path)
    products = {part.key: part.product if part.product is not None else part.shape for part in cad.parts}
    faces = sum(count_faces(shape) for shape in products.values())
    if faces > MAX_FACES:
        raise MeshtumbleError(f"{path}: {faces} B-rep faces, more than the {MAX_FACES} one file may hold")
    return cad


def _grouped(path: Path, cad, union: bool):
    """``cad`` with each part given its product (a part's own shape when the file has no product
    structure); with ``union``, one part of every solid of the file."""
    from ..cad.read import CadPart
    from ..cad.solids import compound_of

    if union and len(cad.parts) > 1:  # every solid of the file fused: one part
        whole = compound_of([part.shape for part in cad.parts])
        return dataclasses.replace(cad, parts=(CadPart(path.stem, whole, np.eye(4), product=whole),), assembly=False)
    parts = tuple(
        part if part.product is not None else dataclasses.replace(part, product=part.shape, key=f"part{i}")
        for i, part in enumerate(cad.parts)
    )
    return dataclasses.replace(cad, parts=parts)


def _product(part, where: str, union: bool):
    """``part``'s product checked, fused (``union``) and integrated: a :class:`Product`."""
    from ..cad import DEFAULT_TOLERANCE
    from ..cad.products import check_placed_resolution, make_product
    from ..cad.solids import check_solids, fuse, integrate
    from ..cad.tessellate import bounds

    solids = check_solids(part.product, where)
    check_placed_resolution(*bounds([solids.compound]), np.eye(4), where)  # before it is integrated
    summary, solids = integrate(fuse(solids, where) if union else solids, where, DEFAULT_TOLERANCE)
    return make_product(solids, summary)


def _overlapping(path: Path, parts, products: dict, strict: bool) -> list[tuple[int, int, float]]:
    """(part, later part, mm³) for each pair of the file's placed solids that overlap, found
    exactly (:func:`meshtumble.cad.overlap.overlaps`); refused under ``strict``."""
    from ..cad.overlap import overlaps
    from ..cad.products import instance_boxes

    solids, volumes, owner, boxes = [], [], [], []
    for index, part in enumerate(parts):
        product = products[part.key]
        moved = [s if part.location is None else s.Moved(part.location) for s in product.checked.solids]
        solids += moved
        volumes += product.checked.volumes
        owner += [index] * len(moved)
        boxes += instance_boxes(product, part.placement)
    pairs = overlaps(solids, volumes, str(path), boxes=np.array(boxes) if boxes else None)
    if pairs and strict:
        first = pairs[0]
        names = f"{parts[owner[first.first]].name!r} and {parts[owner[first.second]].name!r}"
        raise MeshtumbleError(
            f"{path}: {len(pairs)} pair{'s' if len(pairs) > 1 else ''} of solids overlap ({names}: "
            f"{first.volume:.6g} mm³ in common), refused by --strict (--union fuses them)"
        )
    return [(owner[p.first], owner[p.second], p.volume) for p in pairs]


def _overlap_note(parts, overlapping, summaries, unit: str | None) -> str:
    """The warning for overlapping solids: how many pairs, their common volume in the file's unit."""
    volume = sum(s.overlap for s in summaries)
    total = sum(s.integrals.volume for s in summaries)
    names = sorted({parts[part].name for pair in overlapping for part in pair[:2]})
    return (
        f"{len(overlapping)} pair{'s' if len(overlapping) > 1 else ''} of solids overlap (found exactly; in "
        f"{', '.join(repr(n) for n in names[:5])}{', ...' if len(names) > 5 else ''}): {volume:.6g} "
        f"{unit or 'mm'}³ in common is counted twice ({volume / total:.3%} of the {total:.6g} {unit or 'mm'}³ summed); "
        f"--union fuses them, --strict refuses"
    )


def _without_empty_parts(cad):
    """``cad`` without its parts that have no face at all (an empty compound or solid encloses
    nothing), with a warning counting them; as it is when all are empty (then it is refused)."""
    from ..cad.solids import count_faces

    kept = tuple(part for part in cad.parts if count_faces(part.shape) > 0)
    if not kept or len(kept) == len(cad.parts):
        return cad
    empty = len(cad.parts) - len(kept)
    note = f"skipped {empty} empty part{'s' if empty > 1 else ''} (compounds or solids without faces)"
    return dataclasses.replace(cad, parts=kept, assembly=len(kept) > 1, warnings=(*cad.warnings, note))


def _deflection(path: Path, deflection, size: float) -> tuple[float, float]:
    """The linear (mm) and angular (rad) deflection of a file of bounding-box diagonal ``size``
    (mm): ``deflection``'s, else the defaults; refused when finer than the finest."""
    from ..cad import (
        DEFAULT_ANGULAR_DEFLECTION,
        DEFAULT_RELATIVE_DEFLECTION,
        FINEST_ANGULAR_DEFLECTION,
        FINEST_RELATIVE_DEFLECTION,
    )

    if not (np.isfinite(size) and size > 0):
        raise MeshtumbleError(f"{path}: no size to tessellate at (its bounding box is empty)")
    linear = None if deflection is None else deflection.linear
    angular = None if deflection is None else deflection.angular
    # never below 1e-6 mm: OpenCASCADE's confusion distance is 1e-7 mm (it refuses finer)
    linear_mm = linear / MM if linear is not None else max(DEFAULT_RELATIVE_DEFLECTION * size, COARSEST_FLOOR)
    angular = DEFAULT_ANGULAR_DEFLECTION if angular is None else angular
    finest = max(FINEST_RELATIVE_DEFLECTION * size, COARSEST_FLOOR)
    if linear_mm < finest:
        raise MeshtumbleError(
            f"{path}: a linear deflection of {linear_mm:.3g} mm is finer than the finest, {finest:.3g} mm "
            f"({FINEST_RELATIVE_DEFLECTION:g} of the part's {size:.4g} mm diagonal, and 1e-6 mm): its facets "
            f"would not fit in memory (the mass properties are exact whatever the deflection)"
        )
    if angular < FINEST_ANGULAR_DEFLECTION:
        raise MeshtumbleError(
            f"{path}: an angular deflection of {np.degrees(angular):.3g} deg is finer than the finest, "
            f"{np.degrees(FINEST_ANGULAR_DEFLECTION):g} deg: its facets would not fit in memory "
            f"(the mass properties are exact whatever the deflection)"
        )
    return linear_mm, angular
