"""Inertia tensors: parallel-axis shifts, principal frames and Inventor-style rotation angles.

Tensor convention throughout: ``I = ∫ (|r|² E − r rᵀ) dm``, so ``Ixy = −∫ x y dm``.
"""

from __future__ import annotations

from itertools import permutations, product

import numpy as np

#: relative gap below which two principal moments count as equal (axes then arbitrary in their plane)
EQUAL_MOMENTS_RTOL = 1e-9


#: relative round-off allowed in the triangle inequality I1 + I2 ≥ I3 (a thin flat plate has
#: I1 + I2 = I3 exactly, which summation may miss by a few ulps of I3)
TRIANGLE_RTOL = 1e-9


def physical_violation(moments: np.ndarray, rtol: float = TRIANGLE_RTOL) -> str | None:
    """Which condition a rigid body's principal moments break, or None if they are valid.

    A real body's principal moments are positive and obey the triangle inequality
    ``Ia + Ib ≥ Ic`` for every permutation (docs/mass-properties.md §5; MuJoCo's compiler and Drake's
    ``IsPhysicallyValid`` check the same); for ascending moments only ``I1 + I2 ≥ I3`` can fail.

    Parameters
    ----------
    moments : array_like, shape (3,)
        Principal moments, kg·m², in any order.
    rtol : float
        Round-off allowed in the triangle inequality, relative to the largest moment.

    Returns
    -------
    str or None
        ``"I1 > 0 violated"`` or ``"I1 + I2 ≥ I3 violated"`` (ascending labels), else None.
    """
    i1, i2, i3 = np.sort(np.asarray(moments, dtype=float))
    if not np.all(np.isfinite([i1, i2, i3])):
        return "finite moments violated"
    if not i1 > 0:
        return "I1 > 0 violated"
    if i1 + i2 < i3 * (1 - rtol):
        return "I1 + I2 ≥ I3 violated"
    return None


#: the three answers of :func:`classify_symmetry`
SYMMETRIES = ("asymmetric", "axisymmetric", "spherical")


def _equal(a: float, b: float, rtol: float) -> bool:
    return abs(b - a) <= rtol * max(abs(a), abs(b))


def classify_symmetry(moments, rtol: float) -> tuple[str, int | None]:
    """Whether principal moments are all different, two equal, or three equal within ``rtol``.

    Tessellation leaves the equal moments of a symmetric part unequal by ~1e-8 (docs/stability.md §4),
    so equality is judged within a relative tolerance above that noise.

    Parameters
    ----------
    moments : array_like, shape (3,)
        Ascending principal moments, kg·m².
    rtol : float
        Two moments ``a ≤ b`` are equal when ``b − a ≤ rtol · b``.

    Returns
    -------
    symmetry : {"asymmetric", "axisymmetric", "spherical"}
        ``"spherical"`` when the smallest and the largest are equal; ``"axisymmetric"`` when
        one neighbouring pair is (the closer pair, relative to its larger moment, if both are).
    axis : int or None
        For ``"axisymmetric"`` the index (0 or 2) of the symmetry axis, the moment that differs
        from the other two; else None.
    """
    i1, i2, i3 = (float(m) for m in moments)
    if _equal(i1, i3, rtol):
        return "spherical", None
    low, high = _equal(i1, i2, rtol), _equal(i2, i3, rtol)
    if low and high:  # a chain of two small gaps: the closer pair is the equal one
        low = (i2 - i1) / i2 <= (i3 - i2) / i3
        high = not low
    if low:
        return "axisymmetric", 2
    if high:
        return "axisymmetric", 0
    return "asymmetric", None


def symmetrized_moments(moments, symmetry: str, axis: int | None) -> np.ndarray:
    """The moments with the equal ones replaced by their mean (ascending order kept), kg·m²."""
    moments = np.array(moments, dtype=float)
    if symmetry == "spherical":
        moments[:] = moments.mean()
    elif symmetry == "axisymmetric":
        pair = [1, 2] if axis == 0 else [0, 1]
        moments[pair] = moments[pair].mean()
    return moments


def parallel_axis(inertia_centroid: np.ndarray, mass: float, point: np.ndarray) -> np.ndarray:
    """Inertia tensor about a point, from the tensor about the centroid (Steiner's theorem).

    Parameters
    ----------
    inertia_centroid : ndarray, shape (3, 3)
        kg·m², about the centroid.
    mass : float
        kg.
    point : ndarray, shape (3,)
        Position of the centroid relative to the new reference point, m.

    Returns
    -------
    ndarray, shape (3, 3)
        kg·m², about the new point, same axes.
    """
    return inertia_centroid + point_mass_inertia(mass, point)


def point_mass_inertia(mass, at) -> np.ndarray:
    """Inertia tensor of point masses about the origin: ``m (|r|² E − r rᵀ)`` (tensor convention).

    Parameters
    ----------
    mass : float or ndarray, shape (...)
        kg.
    at : ndarray, shape (..., 3)
        Positions relative to the reference point, m.

    Returns
    -------
    ndarray, shape (..., 3, 3)
        kg·m².
    """
    r = np.asarray(at, dtype=float)
    m = np.asarray(mass, dtype=float)[..., None, None]
    return m * (np.einsum("...i,...i->...", r, r)[..., None, None] * np.eye(3) - r[..., :, None] * r[..., None, :])


def _canonical_sign(axis: np.ndarray) -> np.ndarray:
    """Flip ``axis`` so its largest-magnitude component is positive (a reproducible choice)."""
    return axis if axis[np.argmax(np.abs(axis))] > 0 else -axis


def principal_frame(inertia: np.ndarray, equal_rtol: float = EQUAL_MOMENTS_RTOL) -> tuple[np.ndarray, np.ndarray]:
    """Principal moments (ascending) and a right-handed principal frame.

    Parameters
    ----------
    inertia : ndarray, shape (3, 3)
        Symmetric inertia tensor, kg·m².
    equal_rtol : float
        Moments equal within this relative tolerance (as :func:`classify_symmetry` judges
        them) have axes arbitrary in their plane, chosen nearest the coordinate axes
        (``massprops`` passes its symmetry tolerance, so a tessellated torus gets part-aligned
        axes instead of whatever the 1e-8 noise picks).

    Returns
    -------
    moments : ndarray, shape (3,)
        Ascending, kg·m².
    axes : ndarray, shape (3, 3)
        Rows are unit principal axes in the tensor's coordinates, in the order of ``moments``;
        ``det(axes) = +1``. Each axis points so that its largest component is positive, except
        that the last one is reversed where needed to make the frame right-handed. Where moments
        are equal, the axes in that eigenspace are chosen nearest the coordinate axes.
    """
    sym = 0.5 * (inertia + inertia.T)
    moments, vectors = np.linalg.eigh(sym)
    axes = vectors.T.copy()
    symmetry, single = classify_symmetry(moments, equal_rtol)
    if symmetry == "spherical":  # every frame is principal
        axes = np.eye(3)
    elif symmetry == "axisymmetric":  # two equal moments: pick the in-plane axis nearest a coordinate axis
        pair = [0, 1] if single == 2 else [1, 2]
        projector = axes[pair].T @ axes[pair]
        nearest = projector[np.argmax(np.einsum("ij,ij->j", projector, projector))]
        first = nearest / np.linalg.norm(nearest)
        axes[pair[0]] = first
        axes[pair[1]] = np.cross(axes[single], first) if single == 2 else np.cross(first, axes[single])
        if single == 2:
            axes[pair[1]] = -axes[pair[1]]
    axes = np.array([_canonical_sign(a) for a in axes])
    if np.linalg.det(axes) < 0:
        axes[2] = -axes[2]
    return moments, axes


def _proper_axis_relabellings() -> list[tuple[tuple[int, ...], np.ndarray]]:
    """The 24 ways to relabel and re-sign three axes that keep a frame right-handed."""
    out = []
    for perm in permutations(range(3)):
        for signs in product((1.0, -1.0), repeat=3):
            matrix = np.zeros((3, 3))
            matrix[range(3), perm] = signs
            if np.linalg.det(matrix) > 0:
                out.append((perm, np.array(signs)))
    return out


_RELABELLINGS = _proper_axis_relabellings()
#: the same as arrays (24, 3): axis index and sign of each relabelling's rows, for one vectorised pass
_PERMS = np.array([perm for perm, _ in _RELABELLINGS])
_SIGNS = np.array([signs for _, signs in _RELABELLINGS])


def inventor_principal(moments: np.ndarray, axes: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Relabel a principal frame the way Inventor shows it: I1, I2, I3 nearest the x, y, z axes.

    Of the 24 right-handed relabellings of the principal axes, the one whose rotation from the
    part frame is smallest (largest trace) is chosen.

    Parameters
    ----------
    moments : ndarray, shape (3,)
        kg·m², in the order of ``axes``.
    axes : ndarray, shape (3, 3)
        Rows are unit principal axes, right-handed.

    Returns
    -------
    moments : ndarray, shape (3,)
        (I1, I2, I3), kg·m².
    axes : ndarray, shape (3, 3)
        Rows: the principal axes of I1, I2, I3; right-handed.
    """
    axes = np.asarray(axes)
    traces = (_SIGNS * axes[_PERMS, np.arange(3)]).sum(axis=1)  # trace of each relabelled frame
    best = int(np.argmax(traces))  # the first of equal traces, as max() over the list would pick
    perm, signs = _PERMS[best], _SIGNS[best]
    return moments[perm], signs[:, None] * axes[perm]


def rotation_to_principal_deg(axes: np.ndarray) -> np.ndarray:
    """Angles (Rx, Ry, Rz) in degrees of the rotation carrying the part axes onto ``axes``.

    ``R = Rz(Rz)·Ry(Ry)·Rx(Rx)`` (rotate about x, then the fixed y, then the fixed z), whose
    columns are the rows of ``axes``. At the gimbal lock (Ry = ±90°) Rx is set to 0.

    Parameters
    ----------
    axes : ndarray, shape (3, 3)
        Rows are the target unit axes in part coordinates, right-handed.

    Returns
    -------
    ndarray, shape (3,)
        Degrees; Rx, Rz in (−180, 180], Ry in [−90, 90].
    """
    r = np.asarray(axes, dtype=float).T
    ry = np.arcsin(np.clip(-r[2, 0], -1.0, 1.0))
    if np.hypot(r[2, 1], r[2, 2]) < 1e-12:
        rx, rz = 0.0, np.arctan2(-r[0, 1], r[1, 1])
    else:
        rx, rz = np.arctan2(r[2, 1], r[2, 2]), np.arctan2(r[1, 0], r[0, 0])
    return np.degrees([rx, ry, rz]) + 0.0  # + 0.0 turns −0.0 into 0.0


def rotation_from_deg(angles_deg) -> np.ndarray:
    """The rotation ``R = Rz(Rz)·Ry(Ry)·Rx(Rx)`` of angles (Rx, Ry, Rz) in degrees about the fixed axes.

    The inverse of :func:`rotation_to_principal_deg` (the report's "rotation to principal"
    convention, also the assembly's ``rotate_deg`` and ``--frame``): its columns are the rotated
    x, y, z axes; a point ``p`` goes to ``R p``.

    Parameters
    ----------
    angles_deg : array_like, shape (3,)
        Rx, Ry, Rz, degrees.

    Returns
    -------
    ndarray, shape (3, 3)
        Proper rotation (det +1).
    """
    # reduced to one turn in degrees first (exact), so that 7.2e17° is 0°, not its rounded radians
    rx, ry, rz = np.radians(np.fmod(np.asarray(angles_deg, dtype=float), 360.0))
    cx, sx, cy, sy, cz, sz = np.cos(rx), np.sin(rx), np.cos(ry), np.sin(ry), np.cos(rz), np.sin(rz)
    about_x = np.array([[1.0, 0.0, 0.0], [0.0, cx, -sx], [0.0, sx, cx]])
    about_y = np.array([[cy, 0.0, sy], [0.0, 1.0, 0.0], [-sy, 0.0, cy]])
    about_z = np.array([[cz, -sz, 0.0], [sz, cz, 0.0], [0.0, 0.0, 1.0]])
    return about_z @ about_y @ about_x
