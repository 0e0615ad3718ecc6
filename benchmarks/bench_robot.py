"""A robot description audited against analyzing its meshes one by one, in one process.

    python benchmarks/bench_robot.py [--links 30] [--triangles 1000000] [--repeat 3]

Writes a URDF of ``--links`` links in a chain, each link a binary STL prism (a cylinder of many
sections; half of them in mm with ``<mesh scale="0.001 0.001 0.001">``, half in metres) offset by its visual origin, the
meshes ``--triangles`` in all. Times, best of ``--repeat``, in this one process:

* robot    — :func:`meshtumble.robots.audit_description` (parse, every mesh loaded and checked,
  every link's inertial, errors and verdict);
* one by one — :func:`meshtumble.geometry.load_part` + :func:`meshtumble.massprops.analyze` of
  each mesh file in turn (the path of ``meshtumble analyze`` on each).

Prints the ratio robot / one-by-one (goal: ≤ 2).
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path


def write_robot(folder: Path, links: int, triangles: int) -> tuple[Path, list[tuple[Path, str]]]:
    """The URDF and its meshes (path, unit)."""
    import trimesh

    per_link = triangles // links
    sections = max(3, per_link // 4)  # a closed prism has 4 triangles per section
    meshes, body = [], []
    for i in range(links):
        sphere = trimesh.creation.cylinder(radius=0.03 + 0.002 * i, height=0.1, sections=sections)
        unit = "mm" if i % 2 else "m"
        scale = 1000.0 if unit == "mm" else 1.0
        path = folder / f"link{i}.stl"
        sphere.apply_scale(scale)
        sphere.export(path)
        meshes.append((path, unit))
        s = 1.0 / scale
        body.append(
            f'<link name="l{i}"><inertial><origin xyz="0 0 0.05"/><mass value="{1 + i * 0.1}"/>'
            f'<inertia ixx="1e-3" ixy="0" ixz="0" iyy="1e-3" iyz="0" izz="1e-3"/></inertial>'
            f'<visual><origin xyz="0 0 0.05" rpy="0.1 0.2 0.3"/><geometry>'
            f'<mesh filename="{path.name}" scale="{s} {s} {s}"/></geometry></visual></link>'
        )
        if i:
            body.append(
                f'<joint name="j{i}" type="revolute"><parent link="l{i - 1}"/><child link="l{i}"/>'
                f'<origin xyz="0 0 0.1"/><axis xyz="0 1 0"/></joint>'
            )
    urdf = folder / "robot.urdf"
    urdf.write_text(f'<robot name="bench">{"".join(body)}</robot>')
    return urdf, meshes


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--links", type=int, default=30)
    parser.add_argument("--triangles", type=int, default=1_000_000)
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    from meshtumble.geometry import load_part
    from meshtumble.massprops import analyze
    from meshtumble.materials import Material
    from meshtumble.robots import audit_description

    material = Material("benchmark", 1000.0, "bench_robot.py")
    with tempfile.TemporaryDirectory() as tmp:
        urdf, meshes = write_robot(Path(tmp), args.links, args.triangles)
        total = sum(len(load_part(p, units=u).faces) for p, u in meshes)
        robot_times, single_times = [], []
        for _ in range(args.repeat):
            t0 = time.perf_counter()
            _, rows, _ = audit_description(urdf)
            robot_times.append(time.perf_counter() - t0)
            assert all(r.computed is not None for r in rows)
            t0 = time.perf_counter()
            for path, unit in meshes:
                analyze(load_part(path, units=unit), material)
            single_times.append(time.perf_counter() - t0)
    robot, single = min(robot_times), min(single_times)
    print(f"robot: {args.links} links, {total} triangles")
    print(f"audit_description      {robot:8.3f} s")
    print(f"meshes one by one      {single:8.3f} s")
    print(f"ratio robot/one-by-one {robot / single:8.3f}  (goal <= 2)")


if __name__ == "__main__":
    main()
