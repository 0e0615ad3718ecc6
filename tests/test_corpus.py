"""A real-world corpus: public meshes loaded, checked and integrated (issue 7, item 11).

The files under ``tests/data/corpus/`` come from public repositories with permissive licences;
``SOURCES.tsv`` names each one's repository, path, commit and licence, the unit it is loaded in
and what is expected of it:

* ``closed`` — :func:`meshtumble.geometry.load_part` accepts it (fixing inconsistent or inverted
  winding with a warning; a body inside another, wound the other way, is a cavity) and
  :func:`meshtumble.massprops.analyze` gives volume, mass, centroid and the inertia tensor at the
  centroid that agree to 1e-9 (relative) with two independent programs:

  - **trimesh**: the file loaded with ``process=True`` (vertices merged), its winding made
    consistent by ``trimesh.repair.fix_winding`` and each body turned outward (a body inside
    another, at odd depth, inward: a void), then ``trimesh.triangles.mass_properties`` in metres.
    Compared only where trimesh sees a watertight volume (``is_volume``); the test ids list
    those files.
  - **MuJoCo**: one body with a free joint and a mesh geom of density 1000, the mesh's
    ``inertia="exact"`` (MuJoCo's exact volumetric integration, which refuses a mesh with
    inconsistent orientation), read back as ``body_mass``, ``body_ipos``, ``body_iquat`` and
    ``body_inertia``. Mass, volume and centre of mass are held to 1e-9, the principal moments to
    1e-9 beyond what MuJoCo's frame leaves off its diagonal (Weyl's bound), and so is meshtumble's tensor
    turned into MuJoCo's principal frame (its diagonal against
    MuJoCo's moments). What that turned tensor keeps off its diagonal is held only to
    :data:`MUJOCO_FRAME_TOL`: MuJoCo's Jacobi solver stops its rotations below ~1.4e-6 rad, so
    its ``iquat`` is that coarse (measured on the corpus: up to ~1e-7 of the largest moment).
    The products of inertia are therefore held to 1e-9 by trimesh alone.

  The reference values are computed by those programs at test time; nothing here is a number
  produced by meshtumble.

* ``open:<cause>`` — ``load_part`` refuses it with a :class:`~meshtumble.errors.MeshtumbleError`
  whose message contains ``<cause>`` (``not closed`` for holes and cracks, ``encloses no volume``
  for two-sided or flat surfaces).

What MuJoCo is given, and why (its mesh compiler keeps vertices as float32, and its Jacobi
eigen-solver also stops on an absolute threshold of 1e-12):

* a binary STL whose winding trimesh found consistent and outward is given as it is; anything
  else (ASCII STL, other formats, winding repaired by trimesh) as a binary STL written here from
  trimesh's repaired triangles. Where those float32 corners are not the file's own coordinates,
  MuJoCo is compared with meshtumble reading that same float32 STL (meshtumble's reading of the
  original file is then held to trimesh alone).
* the mesh is scaled by a power of two (exact in binary) so that it spans a few hundred units,
  which keeps MuJoCo's absolute eigen-solver threshold far below 1e-9 of the moments; results
  are scaled back exactly.

No network: every file is in the repository.
"""

from __future__ import annotations

import csv
import functools
import math
from pathlib import Path

import numpy as np
import pytest

from meshtumble.core.winding import solid_angle_winding

CORPUS = Path(__file__).parent / "data" / "corpus"
SOURCES = CORPUS / "SOURCES.tsv"
DENSITY = 1000.0  # kg/m³, for all three programs
RTOL = 1e-9
LICENCES = {"MIT", "BSD", "BSD-2-Clause", "BSD-3-Clause", "Apache-2.0", "Zlib", "CC0-1.0", "CC-BY-4.0"}
COLUMNS = ["file", "repository", "path", "commit", "licence", "units", "expect"]
STL_RECORD = np.dtype([("normal", "<f4", (3,)), ("corners", "<f4", (3, 3)), ("attribute", "<u2")])


def read_sources(path: Path = SOURCES) -> list[dict]:
    """The rows of SOURCES.tsv (tab-separated, header line, ``#`` lines are comments)."""
    with open(path, newline="") as stream:
        lines = [line for line in stream if line.strip() and not line.startswith("#")]
    return list(csv.DictReader(lines, delimiter="\t"))


def metres_per(units: str) -> float:
    from meshtumble.units import LENGTH_M

    return LENGTH_M[units]


# ------------------------------------------------------------------------------------------
# meshtumble


def meshtumble_properties(path: Path, units: str):
    """(Part, MassProperties) from meshtumble's public API."""
    from meshtumble.geometry import load_part
    from meshtumble.massprops import analyze
    from meshtumble.materials import Material

    part = load_part(path, units=units)
    return part, analyze(part, Material("test", DENSITY, "test")).properties


# ------------------------------------------------------------------------------------------
# trimesh


def trimesh_mesh(path: Path):
    """The file as trimesh reads it: one mesh, vertices merged, scene transforms applied."""
    import trimesh

    return trimesh.load(str(path), force="mesh", process=True)


def trimesh_repaired(path: Path):
    """trimesh's mesh with its winding repaired, and what was done.

    ``fix_winding`` makes the winding consistent across each body; each body is then turned
    outward, or inward where it lies inside an odd number of other bodies (a cavity). Returns
    ``(mesh, changed)`` where ``changed`` says whether any face was reversed.
    """
    import trimesh

    mesh = trimesh_mesh(path)
    mesh.merge_vertices(merge_tex=True, merge_norm=True)  # positions only, as a solid needs
    before = mesh.faces.copy()
    trimesh.repair.fix_winding(mesh)
    faces = mesh.faces.copy()
    labels = trimesh.graph.connected_component_labels(mesh.face_adjacency, node_count=len(faces))
    bodies = labels.max() + 1 if len(labels) else 0
    triangles = mesh.vertices[faces]
    depth = np.zeros(max(bodies, 1), dtype=int)
    if 1 < bodies and mesh.is_watertight:  # nesting means something only for closed bodies
        low = np.array([triangles[labels == b].reshape(-1, 3).min(0) for b in range(bodies)])
        high = np.array([triangles[labels == b].reshape(-1, 3).max(0) for b in range(bodies)])
        for b in range(bodies):
            point = triangles[labels == b][0, 0][None]
            for other in range(bodies):
                if other == b or not (np.all(low[other] <= low[b]) and np.all(high[b] <= high[other])):
                    continue
                if abs(solid_angle_winding(triangles[labels == other], point)[0]) > 0.5:
                    depth[b] += 1
    for b in range(bodies):
        tri = triangles[labels == b]
        volume = np.einsum("ij,ij->i", tri[:, 0], np.cross(tri[:, 1], tri[:, 2])).sum() / 6.0
        wanted = 1.0 if depth[b] % 2 == 0 else -1.0
        if volume * wanted < 0:
            faces[labels == b] = faces[labels == b][:, ::-1]
    repaired = trimesh.Trimesh(mesh.vertices, faces, process=False)
    changed = not np.array_equal(before, faces)  # trimesh reverses faces, never rotates them
    return repaired, changed


@functools.cache
def trimesh_reference(path: Path, units: str) -> dict | None:
    """trimesh's mass properties in SI, or None where trimesh sees no watertight volume."""
    import trimesh

    mesh, _ = trimesh_repaired(path)
    if not (mesh.is_watertight and mesh.is_winding_consistent and mesh.is_volume):
        return None
    scale = metres_per(units)
    props = trimesh.triangles.mass_properties(mesh.vertices[mesh.faces] * scale, density=DENSITY)
    return {
        "volume": float(props.volume),
        "mass": float(props.mass),
        "centroid": np.asarray(props.center_mass, dtype=float),
        "inertia": np.asarray(props.inertia, dtype=float),
    }


def trimesh_verdict(path: Path) -> str:
    """A short word on what trimesh thinks of the file (for ids and the survey)."""
    try:
        mesh, changed = trimesh_repaired(path)
    except Exception as exc:
        return f"unreadable: {type(exc).__name__}: {exc}".splitlines()[0]
    return f"watertight={mesh.is_watertight} volume={mesh.is_volume} winding_fixed={changed}"


# ------------------------------------------------------------------------------------------
# MuJoCo


def write_binary_stl(path: Path, triangles: np.ndarray) -> None:
    records = np.zeros(len(triangles), dtype=STL_RECORD)
    records["corners"] = triangles
    with open(path, "wb") as stream:
        stream.write(b"meshtumble corpus test".ljust(80, b" "))
        stream.write(np.uint32(len(records)).astype("<u4").tobytes())
        records.tofile(stream)


def is_binary_stl(path: Path) -> bool:
    size = path.stat().st_size
    if path.suffix.lower() != ".stl" or size < 84:
        return False
    with open(path, "rb") as stream:
        stream.seek(80)
        count = int(np.frombuffer(stream.read(4), "<u4")[0])
    return 84 + 50 * count == size


def mujoco_input(path: Path, workdir: Path) -> tuple[Path, bool]:
    """The binary STL MuJoCo is given, and whether it holds exactly the file's own coordinates.

    The file itself where it is a binary STL whose winding trimesh leaves alone; else one
    written from trimesh's repaired triangles (float32, as MuJoCo keeps its vertices).
    """
    mesh, changed = trimesh_repaired(path)
    if is_binary_stl(path) and not changed:
        return path, True
    triangles = np.asarray(mesh.vertices[mesh.faces], dtype=np.float64)
    written = workdir / f"{path.stem}.mujoco.stl"
    write_binary_stl(written, triangles)
    return written, bool(np.array_equal(triangles.astype(np.float32).astype(np.float64), triangles))


def mujoco_reference(stl: Path, units: str) -> dict:
    """MuJoCo's exact mesh inertia of a binary STL, in SI (``units`` per file unit)."""
    import mujoco

    corners = np.fromfile(stl, dtype=STL_RECORD, offset=84)["corners"].astype(np.float64)
    extent = float(np.linalg.norm(corners.reshape(-1, 3).max(0) - corners.reshape(-1, 3).min(0)))
    k = 8 - math.floor(math.log2(extent))  # extent · 2**k in [256, 512): exact scaling
    s = 2.0**k
    xml = f"""
<mujoco>
  <compiler meshdir="{stl.parent.resolve()}"/>
  <asset><mesh name="part" file="{stl.name}" scale="{s!r} {s!r} {s!r}" inertia="exact"/></asset>
  <worldbody>
    <body name="part"><freejoint/><geom type="mesh" mesh="part" density="{DENSITY!r}"/></body>
  </worldbody>
</mujoco>"""
    model = mujoco.MjModel.from_xml_string(xml)
    body = model.body("part").id
    length = metres_per(units) / s  # metres per MuJoCo unit
    mass = float(model.body_mass[body]) * length**3
    quat = np.array(model.body_iquat[body], dtype=float)
    rotation = np.zeros(9)
    mujoco.mju_quat2Mat(rotation, quat)
    rotation = rotation.reshape(3, 3)
    moments = np.array(model.body_inertia[body], dtype=float) * length**5
    return {
        "volume": mass / DENSITY,
        "mass": mass,
        "centroid": np.array(model.body_ipos[body], dtype=float) * length,
        "rotation": rotation,  # columns: MuJoCo's principal axes, in the order of moments
        "moments": moments,
        "inertia": rotation @ np.diag(moments) @ rotation.T,
    }


# ------------------------------------------------------------------------------------------
# comparison


#: MuJoCo's Jacobi eigen-solver (``mjuu_eig3``) stops once its next rotation has cos θ > 1 − 1e-12,
#: i.e. θ below ~1.4e-6 rad, so its principal frame (``body_iquat``) is that coarse; a tensor
#: rebuilt from it keeps off-diagonal terms up to θ·(gap of the moments). Those, and only those,
#: are held to this bound (relative to the largest moment); all else to RTOL.
MUJOCO_FRAME_TOL = 2e-6


def differences(properties, reference: dict, extent: float) -> dict[str, float]:
    """Relative differences of meshtumble's properties from a reference.

    Volume and mass by value; the centroid by the part's size (bounding-box diagonal); tensors
    and moments by the largest principal moment (eigenvalues move by at most the tensor's
    change, so this is the scale they are defined at). A reference with a principal frame
    (MuJoCo's ``rotation`` and ``moments`` in its axes' order) is compared in that frame:
    ``frame_diagonal`` is meshtumble's tensor turned into it against those moments (as precise
    as the tensor itself), ``frame_off_diagonal`` what is left off its diagonal (the frame's
    own error, see :data:`MUJOCO_FRAME_TOL`), and the sorted ``principal_moments`` may differ by
    no more than that residual allows (Weyl: by at most the norm of the off-diagonal part).
    """
    scale = float(np.max(np.abs(properties.principal_moments)))
    out = {
        "volume": abs(properties.volume / reference["volume"] - 1.0),
        "mass": abs(properties.mass / reference["mass"] - 1.0),
        "centroid": float(np.max(np.abs(properties.centroid - reference["centroid"]))) / extent,
    }
    if "rotation" not in reference:
        out["inertia"] = float(np.max(np.abs(properties.inertia_centroid - reference["inertia"]))) / scale
        moments = np.linalg.eigvalsh(reference["inertia"])
        out["principal_moments"] = float(np.max(np.abs(properties.principal_moments - moments))) / scale
        return out
    rotation = reference["rotation"]
    turned = rotation.T @ properties.inertia_centroid @ rotation
    off = turned - np.diag(turned.diagonal())
    residual = float(np.linalg.norm(off)) / scale
    out["frame_diagonal"] = float(np.max(np.abs(turned.diagonal() - reference["moments"]))) / scale
    out["frame_off_diagonal"] = float(np.max(np.abs(off))) / scale
    moments = np.sort(reference["moments"])
    out["principal_moments"] = max(
        0.0, float(np.max(np.abs(properties.principal_moments - moments))) / scale - residual
    )
    return out


def assert_agrees(properties, reference: dict, extent: float, who: str) -> None:
    diffs = differences(properties, reference, extent)
    bounds = {k: MUJOCO_FRAME_TOL if k == "frame_off_diagonal" else RTOL for k in diffs}
    bad = {k: v for k, v in diffs.items() if not v <= bounds[k]}
    assert not bad, f"meshtumble differs from {who}: " + ", ".join(
        f"{k} {v:.2e} (bound {bounds[k]:g})" for k, v in bad.items()
    )


def part_extent(part) -> float:
    return float(np.linalg.norm(part.vertices.max(0) - part.vertices.min(0)))


# ------------------------------------------------------------------------------------------
# the tests

ROWS = read_sources() if SOURCES.exists() else []
CLOSED = [r for r in ROWS if r["expect"] == "closed"]
OPEN = [r for r in ROWS if r["expect"].startswith("open:")]


def _id(row: dict) -> str:
    return row["file"]


def _trimesh_sees_volume(row: dict) -> bool:
    try:
        return trimesh_reference(CORPUS / row["file"], row["units"]) is not None
    except Exception:
        return False


def test_sources_describe_every_file():
    """SOURCES.tsv lists every corpus file once, with a permissive licence, a known unit and an
    expectation; the corpus stays under 5 MB."""
    from meshtumble.units import LENGTH_M

    assert ROWS, "SOURCES.tsv is empty"
    with open(SOURCES, newline="") as stream:
        header = next(line for line in stream if not line.startswith("#")).rstrip("\n").split("\t")
    assert header == COLUMNS
    files = sorted(p.name for p in CORPUS.iterdir() if p.name != "SOURCES.tsv")
    assert sorted(r["file"] for r in ROWS) == files
    for row in ROWS:
        assert row["licence"] in LICENCES, row
        assert row["units"] in LENGTH_M, row
        assert len(row["commit"]) == 40 and int(row["commit"], 16) >= 0, row
        assert row["expect"] == "closed" or (row["expect"].startswith("open:") and len(row["expect"]) > 5), row
    assert sum((CORPUS / f).stat().st_size for f in files) < 5_000_000
    assert len(CLOSED) >= 20 and len(OPEN) >= 4


@pytest.mark.parametrize("row", CLOSED, ids=_id)
def test_closed_file_is_accepted(row):
    """Each closed file loads; its bodies are all kept and its volume is positive."""
    part, properties = meshtumble_properties(CORPUS / row["file"], row["units"])
    assert part.closed
    assert properties.volume > 0 and properties.mass > 0
    assert np.all(properties.principal_moments > 0)


@pytest.mark.parametrize("row", [r for r in CLOSED if _trimesh_sees_volume(r)], ids=_id)
def test_closed_file_agrees_with_trimesh(row):
    """Volume, mass, centroid and the inertia tensor at the centroid agree with trimesh's."""
    path = CORPUS / row["file"]
    part, properties = meshtumble_properties(path, row["units"])
    assert_agrees(properties, trimesh_reference(path, row["units"]), part_extent(part), "trimesh")


def test_trimesh_compares_most_closed_files():
    """trimesh is a reference for most of the closed corpus (the rest rests on MuJoCo)."""
    compared = [r["file"] for r in CLOSED if _trimesh_sees_volume(r)]
    assert len(compared) >= len(CLOSED) // 2, compared


@pytest.mark.parametrize("row", CLOSED, ids=_id)
def test_closed_file_agrees_with_mujoco(row, tmp_path):
    """Mass, centre of mass, principal moments and the tensor rebuilt from MuJoCo's principal
    frame agree with MuJoCo's exact mesh inertia."""
    path = CORPUS / row["file"]
    stl, own_coordinates = mujoco_input(path, tmp_path)
    reference = mujoco_reference(stl, row["units"])
    part, properties = meshtumble_properties(path if own_coordinates else stl, row["units"])
    assert_agrees(properties, reference, part_extent(part), "MuJoCo")


@pytest.mark.parametrize("row", OPEN, ids=_id)
def test_open_file_is_refused_with_its_cause(row):
    """Each open file is refused, one line naming the file and the cause."""
    from meshtumble.errors import MeshtumbleError

    cause = row["expect"].split(":", 1)[1]
    path = CORPUS / row["file"]
    with pytest.raises(MeshtumbleError) as refusal:
        meshtumble_properties(path, row["units"])
    message = str(refusal.value)
    assert cause in message, message
    assert "\n" not in message and str(path) in message
