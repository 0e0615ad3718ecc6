"""A STEP part of ~1000 faces: exact B-rep integration against tessellating it and running the mesh
path; and what OpenCASCADE's import costs, kept out of ``--help`` and of the mesh-only path.

    python benchmarks/bench_step.py [--holes 30] [--repeat 3]

The part: a 300 × 300 × 10 mm plate drilled with ``holes`` × ``holes`` through holes of 4 mm
diameter (``holes² + 6`` faces: 906 at the default), built with OpenCASCADE and written as STEP
into a temporary folder. Timed in this process, the best of ``--repeat``, each stage on its own:

* read      — ``meshtumble.cad.read.read_cad``: parse the STEP file, translate its shapes (XCAF);
* brep      — the checks and ``BRepGProp`` integration of the solid (what the mass properties are);
* tessellate — ``BRepMesh`` at the default deflection (1e-4 of the diagonal, 0.1 rad) and the soup;
* mesh path — that soup welded, checked and integrated (``part_from_soup`` +
  ``properties_from_integrals``): what a mesh file's analysis does after reading.

Ratios are against ``brep``. Then, each in a fresh process (best of ``--repeat``), the import
costs against ``python -c pass``: ``meshtumble --help``, the mesh-only path (``load_part`` of an
STL), both checked to leave ``OCP`` unimported, and ``import`` of the OCP modules a STEP read uses.

    python benchmarks/bench_step.py --placements 1000

A product (the plate drilled with 10 × 10 holes) placed once and ``--placements`` times, side by
side, in a STEP assembly: ``analyze_part`` of each (parse, translate, checks, integration, overlap,
tessellation in a child process, then the mass properties of the copies in closed form), both in
this run, their ratio against the goal (≤ 2×) and whether it is met; and the reader's whole soup
(every copy's triangles, what the recording and exports expand to), without a goal.

    python benchmarks/bench_step.py --files A.step B.stp ...

Public STEP files (none is shipped: give their paths): for each, ``read_cad_file`` against
OpenCASCADE's own ``STEPControl_Reader`` read and ``BRepGProp`` volume integration of each solid
(Eps 1e-12), in the same run, and their ratio (the goal: each ≤ 3×; the median is printed too).
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path


def plate(holes: int):
    """The drilled plate (mm) as a TopoDS_Shape."""
    from OCP.BRep import BRep_Builder
    from OCP.BRepAlgoAPI import BRepAlgoAPI_Cut
    from OCP.BRepPrimAPI import BRepPrimAPI_MakeBox, BRepPrimAPI_MakeCylinder
    from OCP.gp import gp_Ax2, gp_Dir, gp_Pnt
    from OCP.OCP.collections import List_TopoDS_Shape as TopTools_ListOfShape
    from OCP.TopoDS import TopoDS_Compound

    side, pitch = 300.0, 300.0 / holes
    box = BRepPrimAPI_MakeBox(gp_Pnt(0, 0, 0), side, side, 10.0).Shape()
    tools = TopTools_ListOfShape()
    compound, builder = TopoDS_Compound(), BRep_Builder()
    builder.MakeCompound(compound)
    for i in range(holes):
        for j in range(holes):
            axis = gp_Ax2(gp_Pnt((i + 0.5) * pitch, (j + 0.5) * pitch, -1.0), gp_Dir(0, 0, 1))
            builder.Add(compound, BRepPrimAPI_MakeCylinder(axis, 2.0, 12.0).Shape())
    tools.Append(compound)
    arguments = TopTools_ListOfShape()
    arguments.Append(box)
    cut = BRepAlgoAPI_Cut()
    cut.SetArguments(arguments)
    cut.SetTools(tools)
    cut.Build()
    return cut.Shape()


def best(repeat: int, work):
    times, result = [], None
    for _ in range(repeat):
        start = time.perf_counter()
        result = work()
        times.append(time.perf_counter() - start)
    return min(times), result


def process_time(code: str, repeat: int) -> float:
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        subprocess.run([sys.executable, "-c", code], check=True, capture_output=True)
        times.append(time.perf_counter() - start)
    return min(times)


def occt_read_and_integrate(path: Path) -> float:
    """OpenCASCADE alone: read and translate ``path``, integrate each solid's volume (mm³)."""
    from OCP.BRepGProp import BRepGProp
    from OCP.GProp import GProp_GProps
    from OCP.STEPControl import STEPControl_Reader
    from OCP.TopAbs import TopAbs_SOLID
    from OCP.TopExp import TopExp_Explorer

    reader = STEPControl_Reader()
    reader.ReadFile(str(path))
    reader.TransferRoots()
    explorer, volume = TopExp_Explorer(reader.OneShape(), TopAbs_SOLID), 0.0
    while explorer.More():
        props = GProp_GProps()
        BRepGProp.VolumeProperties_s(explorer.Current(), props, 1e-12)
        volume += abs(props.Mass())
        explorer.Next()
    return volume


def bench_files(paths: list[Path], repeat: int) -> None:
    """Each file: meshtumble's read against OpenCASCADE's own read + BRepGProp."""
    from meshtumble.cad.ocp import quiet
    from meshtumble.errors import MeshtumbleError
    from meshtumble.readers.cad import read_cad_file

    print(f"{'file':<44} {'kB':>7} {'OCCT s':>8} {'ours s':>8} {'ratio':>6}  volume agreement")
    ratios = []
    for path in paths:
        with quiet():
            occt, volume = best(repeat, lambda: occt_read_and_integrate(path))  # noqa: B023 - called at once
        try:
            ours, data = best(repeat, lambda: read_cad_file(path))  # noqa: B023 - called at once
        except MeshtumbleError as refusal:
            print(f"{path.name[:44]:<44} {path.stat().st_size / 1e3:7.0f} {occt:8.2f}  refused: {refusal}")
            continue
        mine = sum(b.integrals.volume for b in data.brep)
        scale = 1.0 if data.unit is None else {"mm": 1.0, "cm": 1e3, "m": 1e9, "in": 25.4**3, "um": 1e-9}[data.unit]
        agreement = mine * scale / volume - 1 if volume else float("nan")
        ratios.append(ours / occt)
        print(f"{path.name[:44]:<44} {path.stat().st_size / 1e3:7.0f} {occt:8.2f} {ours:8.2f} {ours / occt:6.2f}  "
              f"{agreement:+.1e}")  # fmt: skip
    if ratios:
        median, over = statistics.median(ratios), sum(ratio > 3 for ratio in ratios)
        print(
            f"median of {len(ratios)} files: {median:.2f} × OpenCASCADE's read + BRepGProp; worst {max(ratios):.2f} ×"
        )
        print(f"each file ≤ 3 × (the goal): {'met' if not over else f'NOT met ({over} of {len(ratios)} over)'}")


def bench_placements(count: int, repeat: int, folder: Path) -> None:
    """A product placed once and ``count`` times: meshtumble's analysis of each (``analyze_part``:
    read, checks, integration, overlaps, tessellation, mass properties), and their ratio; also the
    reader alone asked for the whole soup (what the recording and exports expand to)."""
    from OCP.gp import gp_Trsf, gp_Vec

    from meshtumble.cad.ocp import quiet
    from meshtumble.massprops import analyze_part
    from meshtumble.materials import find_material
    from meshtumble.readers.cad import read_cad_file
    from meshtumble.requests import Deflection, PartSpec

    sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
    from cad.stepfiles import write_assembly

    shape, steel = plate(10), find_material("steel")
    # one deflection for both files (the default, 1e-4 of the diagonal, would mesh the copies of the
    # larger file coarser): that of the plate alone, so that the product's triangles are the same
    deflection = Deflection(1e-4 * 300e-3 * 2**0.5, None)
    times, reads, soups = {}, {}, {}
    for n in (1, count):
        placements = []
        for i in range(n):
            move = gp_Trsf()
            move.SetTranslation(gp_Vec(400.0 * (i % 40), 400.0 * (i // 40), 0.0))
            placements.append(("plate", shape, move))
        path = folder / f"plates{n}.step"
        with quiet():
            write_assembly(path, placements)
        spec = PartSpec(source=str(path), deflection=deflection)
        times[n], analysis = best(repeat, lambda: analyze_part(spec, steel))  # noqa: B023 - called at once
        reads[n], _ = best(repeat, lambda: read_cad_file(path, deflection=deflection, instances=True))  # noqa: B023
        soups[n], data = best(1, lambda: read_cad_file(path, deflection=deflection))  # noqa: B023 - called at once
        mass = analysis.properties.mass
        print(f"  {n:5d} placement{'s' if n > 1 else ' '}: analyze {times[n]:7.2f} s (mass {mass:.6g} kg), "
              f"read {reads[n]:7.2f} s, whole soup read {soups[n]:7.2f} s, {len(data.triangles)} triangles, "
              f"{path.stat().st_size / 1e3:.0f} kB of STEP")  # fmt: skip
    for what, measured in (("analyze", times), ("read (instanced)", reads)):
        ratio = measured[count] / measured[1]
        print(f"  {what}: {count} placements cost {ratio:.2f} × one (goal ≤ 2): {'met' if ratio <= 2 else 'NOT met'}")
    print(f"  (the whole soup, for the recording and exports: {soups[count] / soups[1]:.2f} × one; no goal)")


def bench_only(args) -> int:
    """``--files`` or ``--placements`` alone."""
    if args.files:
        bench_files(args.files, args.repeat)
        return 0
    with tempfile.TemporaryDirectory() as folder:
        bench_placements(args.placements, args.repeat, Path(folder))
    return 0


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--holes", type=int, default=30)
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--placements", type=int, default=None, help="only the placements benchmark, this many")
    parser.add_argument("--files", type=Path, nargs="+", default=None, help="only these public STEP files")
    args = parser.parse_args(argv)
    if args.files or args.placements:
        return bench_only(args)

    import numpy as np

    from meshtumble.cad import DEFAULT_ANGULAR_DEFLECTION, DEFAULT_RELATIVE_DEFLECTION, DEFAULT_TOLERANCE
    from meshtumble.cad.ocp import quiet
    from meshtumble.cad.read import read_cad
    from meshtumble.cad.solids import check_solids, integrate
    from meshtumble.cad.tessellate import diagonal, tessellate
    from meshtumble.cad.write import write_step
    from meshtumble.core.triangles import properties_from_integrals
    from meshtumble.geometry.load import part_from_soup

    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "plate.step"
        with quiet():
            write_step(path, plate(args.holes), name="plate")
        read_time, cad = best(args.repeat, lambda: read_cad(path))
        shape = cad.parts[0].shape
        with quiet():
            brep_time, (summary, checked) = best(
                args.repeat, lambda: integrate(check_solids(shape, "plate"), "plate", DEFAULT_TOLERANCE)
            )
            linear = DEFAULT_RELATIVE_DEFLECTION * diagonal([checked.compound])

            def mesh_once():
                from OCP.BRepTools import BRepTools

                BRepTools.Clean_s(checked.compound)  # drop the last triangulation: mesh afresh
                return tessellate(checked.compound, linear, DEFAULT_ANGULAR_DEFLECTION, "plate")[0]

            mesh_time, soup = best(args.repeat, mesh_once)

        def mesh_path():
            part = part_from_soup(soup.copy(), name="plate", source="plate", units="mm", units_source="file")
            return part, properties_from_integrals(part.integrals, 1.0)

        path_time, (part, _) = best(args.repeat, mesh_path)
        exact = properties_from_integrals(summary.integrals, 1.0)  # mm
        mesh = properties_from_integrals(part.integrals, 1.0)  # m: compared in mm
        mesh_moments = np.diag(mesh.inertia_centroid) * 1e15
        mesh_volume = mesh.volume * 1e9
        stl = Path(folder) / "plate.stl"
        from meshtumble.geometry import write_stl

        write_stl(stl, part)

        print(f"plate: {summary.faces} B-rep faces, {len(soup)} triangles at the default deflection "
              f"({linear:.4g} mm, {DEFAULT_ANGULAR_DEFLECTION} rad)")  # fmt: skip
        rows = [("read (parse + XCAF)", read_time), ("brep (checks + BRepGProp)", brep_time)]
        rows += [("tessellate (BRepMesh + soup)", mesh_time), ("mesh path (weld, checks, integrals)", path_time)]
        for name, seconds in rows:
            print(f"  {name:<38} {seconds * 1e3:9.1f} ms   {seconds / brep_time:6.2f} × brep")
        both = mesh_time + path_time
        print(f"  tessellate + mesh path                 {both * 1e3:9.1f} ms   {both / brep_time:6.2f} × brep")
        moments = mesh_moments / np.diag(exact.inertia_centroid) - 1
        print(f"  mesh against B-rep: volume {mesh_volume / exact.volume - 1:+.2e}, "
              f"Ixx Iyy Izz {moments[0]:+.2e} {moments[1]:+.2e} {moments[2]:+.2e}")  # fmt: skip

        baseline = process_time("pass", args.repeat)
        checks = {
            "meshtumble --help": "import sys\nfrom meshtumble.cli import main\ntry:\n    main(['--help'])\n"
            "except SystemExit:\n    pass\nassert 'OCP' not in sys.modules",
            "mesh-only analyze (STL)": f"import sys\nfrom meshtumble.massprops import analyze_part\n"
            f"from meshtumble.materials import resolve_material\nfrom meshtumble.requests import PartSpec\n"
            f"analyze_part(PartSpec({str(stl)!r}, units='mm'), resolve_material('steel', None))\n"
            f"assert 'OCP' not in sys.modules",
            "import OCP (what a STEP read uses)": "import OCP.STEPCAFControl, OCP.BRepGProp, OCP.BRepMesh, OCP.XCAFDoc",
        }
        print(f"\nimport costs, fresh processes (python -c pass: {baseline * 1e3:.0f} ms)")
        for name, code in checks.items():
            seconds = process_time(code, args.repeat) - baseline
            print(f"  {name:<38} {seconds * 1e3:9.0f} ms above python itself")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
