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
"""

from __future__ import annotations

import argparse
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


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--holes", type=int, default=30)
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args(argv)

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
