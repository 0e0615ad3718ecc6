"""Surfaces that are not solids, for the tests of ``--shell``, ``--hull`` and ``--fill-holes``,
and MuJoCo's mass properties of a mesh (its ``inertia="shell"`` and ``"convex"``)."""

import mujoco
import numpy as np
import trimesh


def tube(radius: float, length: float, sections: int) -> tuple[np.ndarray, np.ndarray]:
    """An open polygonal tube (no caps) about z, from z = −length/2 to +length/2: (vertices, faces)."""
    angles = 2 * np.pi * np.arange(sections) / sections
    ring = np.c_[radius * np.cos(angles), radius * np.sin(angles)]
    vertices = np.r_[np.c_[ring, np.full(sections, -length / 2)], np.c_[ring, np.full(sections, length / 2)]]
    k = np.arange(sections)
    n = (k + 1) % sections
    faces = np.r_[np.c_[k, n, n + sections], np.c_[k, n + sections, k + sections]]
    return vertices, faces


#: MuJoCo keeps a mesh's vertices in float32, moved to their centre: its mass properties of a mesh
#: placed off its centre are good to a few 1e-7 (measured: 3.4e-7 on the open sphere below)
MUJOCO_RTOL = 2e-6


def mujoco_body(vertices, faces, inertia: str, density: float):
    """MuJoCo's mass, centre of mass and inertia tensor (about it, world axes) of a mesh geom."""
    vertex = " ".join(map(repr, np.asarray(vertices, dtype=float).ravel().tolist()))
    face = " ".join(map(str, np.asarray(faces).ravel().tolist()))
    xml = (
        f'<mujoco><asset><mesh name="m" vertex="{vertex}" face="{face}" inertia="{inertia}"/></asset>'
        f'<worldbody><body><freejoint/><geom type="mesh" mesh="m" density="{density!r}"/></body></worldbody></mujoco>'
    )
    model = mujoco.MjModel.from_xml_string(xml)
    rotation = np.zeros(9)
    mujoco.mju_quat2Mat(rotation, model.body_iquat[1])
    rotation = rotation.reshape(3, 3)
    return model.body_mass[1], model.body_ipos[1], rotation @ np.diag(model.body_inertia[1]) @ rotation.T


def open_sphere():
    """An icosphere with five faces taken out, corners exact in float32 (MuJoCo keeps float32)."""
    sphere = trimesh.creation.icosphere(3, radius=0.05)
    vertices = (sphere.vertices + [0.01, -0.02, 0.03]).astype(np.float32).astype(np.float64)
    return vertices, sphere.faces[5:]
