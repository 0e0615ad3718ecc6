"""Blender's side of ``--renderer blender``: run by a Python that imports ``bpy``, never imported by meshtumble.

    python scene.py render GLB OUT_DIR --times T0,T1,... [--size W,H]

imports ``GLB`` (a run's ``tumble.glb``) with Blender's glTF importer, aims a camera at the part and
renders one PNG per time with Workbench (``frame_00000.png``...) into ``OUT_DIR``, printing
``frame K/N`` on standard error after each and a JSON summary on standard output at the end.

Only the standard library, numpy and bpy here: bpy's wheels require numpy < 2, meshtumble numpy ≥ 2,
so the two never share a Python (``meshtumble.blender`` starts this one as a child process).
tests/blender/check_glb.py imports this file too: the check and the renderer read the file the same way.

Frames: the importer keys glTF time t at Blender frame ``t × fps`` (the scene's fps), and turns glTF's
y up into Blender's z up; ``tumble.glb``'s root node turns meshtumble's inertial z up into glTF's y, so
Blender's world is meshtumble's inertial frame.
"""

from __future__ import annotations

import json
import math
import sys
from pathlib import Path

import numpy as np


def _bpy():
    """Blender's module (importable only in Blender's Python)."""
    import bpy  # type: ignore[import-not-found]

    return bpy


def load(glb: Path):
    """Import ``glb`` into an empty scene; return (scene, the one animated mesh object)."""
    bpy = _bpy()
    bpy.ops.wm.read_factory_settings(use_empty=True)
    result = bpy.ops.import_scene.gltf(filepath=str(glb))
    if result != {"FINISHED"}:
        raise SystemExit(f"{glb}: Blender's glTF import returned {result}")
    scene = bpy.context.scene
    animated = [o for o in scene.objects if o.animation_data is not None and o.animation_data.action is not None]
    if len(animated) != 1 or animated[0].type != "MESH":
        raise SystemExit(f"{glb}: expected one animated mesh, found {[(o.name, o.type) for o in animated]}")
    body = animated[0]
    if body.rotation_mode != "QUATERNION":
        raise SystemExit(f"{glb}: {body.name} is rotated in {body.rotation_mode}, not QUATERNION")
    return scene, body


def go_to(scene, t: float) -> float:
    """Set ``scene`` to time ``t`` (s) of the animation (a fractional frame); return the frame."""
    frame = t * scene.render.fps / scene.render.fps_base
    whole = math.floor(frame)
    scene.frame_set(whole, subframe=frame - whole)
    return frame


def aim_camera(scene, body, size: tuple[int, int]) -> None:
    """Workbench, studio light, the materials' colors on a light grey; a camera on the diagonal
    (1, −1, 0.8) looking at the body's origin (the centre of mass, which stays put as it tumbles),
    far enough to keep the whole part in the frame at every attitude."""
    bpy = _bpy()
    scene.render.engine = "BLENDER_WORKBENCH"
    scene.render.resolution_x, scene.render.resolution_y = size
    scene.render.resolution_percentage = 100
    scene.render.film_transparent = False
    scene.render.image_settings.file_format = "PNG"
    scene.render.image_settings.color_mode = "RGB"
    scene.display.shading.light = "STUDIO"
    scene.display.shading.color_type = "MATERIAL"
    world = bpy.data.worlds.new("background")
    world.color = (0.92, 0.92, 0.92)  # Workbench renders the world's color behind the part
    scene.world = world
    go_to(scene, 0.0)
    centre = np.array(body.matrix_world.translation)
    vertices = np.array([v.co for v in body.data.vertices])
    radius = float(np.max(np.linalg.norm(vertices, axis=1))) or 1.0  # about the origin, at any attitude
    camera_data = bpy.data.cameras.new("camera")
    camera = bpy.data.objects.new("camera", camera_data)
    scene.collection.objects.link(camera)
    scene.camera = camera
    direction = np.array([1.0, -1.0, 0.8]) / np.linalg.norm([1.0, -1.0, 0.8])
    # the whole sphere of the part's radius within the narrower field of view
    # (the sensor fits the larger side: camera_data.angle is that side's field of view)
    half_angle = math.atan(math.tan(camera_data.angle / 2) * min(size) / max(size))
    distance = 1.15 * radius / math.sin(half_angle)
    camera.location = tuple(centre + distance * direction)
    target = bpy.data.objects.new("camera target", None)
    scene.collection.objects.link(target)
    target.location = tuple(centre)
    track = camera.constraints.new("TRACK_TO")
    track.target = target
    track.track_axis, track.up_axis = "TRACK_NEGATIVE_Z", "UP_Y"
    camera_data.clip_start, camera_data.clip_end = radius * 0.01, distance + radius * 10


def render(glb: Path, out: Path, times: list[float], size: tuple[int, int]) -> dict:
    """Render ``glb`` at each of ``times`` (s) into ``out/frame_%05d.png``."""
    bpy = _bpy()
    scene, body = load(glb)
    aim_camera(scene, body, size)
    for k, t in enumerate(times):
        go_to(scene, t)
        scene.render.filepath = str(out / f"frame_{k:05d}.png")
        bpy.ops.render.render(write_still=True)
        print(f"frame {k + 1}/{len(times)}", file=sys.stderr, flush=True)
    return {"blender": bpy.app.version_string, "object": body.name, "frames": len(times), "size": list(size)}


def main(argv: list[str]) -> int:
    import argparse

    parser = argparse.ArgumentParser(prog="scene.py")
    sub = parser.add_subparsers(dest="command", required=True)
    frames = sub.add_parser("render")
    frames.add_argument("glb", type=Path)
    frames.add_argument("out", type=Path)
    frames.add_argument("--times", required=True, help="comma-separated times, s")
    frames.add_argument("--size", default="640,480", help="W,H in pixels")
    args = parser.parse_args(argv)
    times = [float(t) for t in args.times.split(",")]
    width, height = (int(v) for v in args.size.split(","))
    print(json.dumps(render(args.glb, args.out, times, (width, height))))
    return 0


if __name__ == "__main__":
    # under `blender --background --python scene.py -- ARGS`, ours follow the "--"
    argv = sys.argv[sys.argv.index("--") + 1 :] if "--" in sys.argv else sys.argv[1:]
    sys.exit(main(argv))
