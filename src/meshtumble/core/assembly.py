"""Totals of placed bodies and the inertia about any point, frame or line (pure numpy, SI).

Each body is given by its mass, centroid and inertia tensor about its centroid, all in one set
of axes (the assembly's). The tensor about a common point is additive; the total's centroid
tensor is the sum of each body's, shifted by the parallel-axis theorem to the total centroid
(taken about the total centroid directly, so an assembly far from its origin loses no digits).
Tensor convention throughout: ``I = ∫ (|r|² E − r rᵀ) dm``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .inertia import parallel_axis, point_mass_inertia, rotation_from_deg


@dataclass(frozen=True, eq=False)
class Totals:
    """Mass, centroid and centroid tensor of several bodies taken as one.

    Attributes
    ----------
    mass : float
        kg.
    centroid : ndarray, shape (3,)
        m.
    inertia_centroid : ndarray, shape (3, 3)
        About ``centroid``, kg·m².
    """

    mass: float
    centroid: np.ndarray
    inertia_centroid: np.ndarray


def combine(
    masses,
    centroids,
    inertias_centroid,
    point_masses=None,
    point_positions=None,
) -> Totals:
    """The total of placed bodies and point masses.

    Parameters
    ----------
    masses : array_like, shape (n,)
        Each body's mass, kg.
    centroids : array_like, shape (n, 3)
        Each body's centroid, m.
    inertias_centroid : array_like, shape (n, 3, 3)
        Each body's tensor about its own centroid, kg·m².
    point_masses : array_like, shape (k,), optional
        kg.
    point_positions : array_like, shape (k, 3), optional
        m.

    Returns
    -------
    Totals
        ``mass = Σ mᵢ``, ``centroid = Σ mᵢ cᵢ / mass``,
        ``inertia_centroid = Σ (Iᵢ + mᵢ (|dᵢ|² E − dᵢ dᵢᵀ))`` with ``dᵢ = cᵢ − centroid``.
    """
    m = np.asarray(masses, dtype=float).reshape(-1)
    c = np.asarray(centroids, dtype=float).reshape(-1, 3)
    tensors = np.asarray(inertias_centroid, dtype=float).reshape(-1, 3, 3)
    if point_masses is not None:
        k = np.asarray(point_masses, dtype=float).reshape(-1)
        m = np.concatenate([m, k])
        c = np.concatenate([c, np.asarray(point_positions, dtype=float).reshape(-1, 3)])
        tensors = np.concatenate([tensors, np.zeros((len(k), 3, 3))])
    mass = float(m.sum())
    centroid = (m @ c) / mass
    inertia = tensors.sum(axis=0) + point_mass_inertia(m, c - centroid).sum(axis=0)
    return Totals(mass, centroid, 0.5 * (inertia + inertia.T))


def inertia_about(inertia_centroid: np.ndarray, mass: float, centroid: np.ndarray, point) -> np.ndarray:
    """The tensor about ``point`` (same axes), from the tensor about the centroid.

    Parameters
    ----------
    inertia_centroid : ndarray, shape (3, 3)
        kg·m².
    mass : float
        kg.
    centroid, point : array_like, shape (3,)
        m, in the same coordinates.

    Returns
    -------
    ndarray, shape (3, 3)
        kg·m².
    """
    return parallel_axis(inertia_centroid, mass, np.asarray(centroid, dtype=float) - np.asarray(point, dtype=float))


def in_frame(inertia: np.ndarray, rotation: np.ndarray) -> np.ndarray:
    """A tensor's components in the frame whose axes are the columns of ``rotation``: ``Rᵀ I R``.

    Parameters
    ----------
    inertia : ndarray, shape (..., 3, 3)
        kg·m², in the original axes.
    rotation : ndarray, shape (3, 3)
        Columns: the frame's unit axes in the original coordinates
        (:func:`~meshtumble.core.inertia.rotation_from_deg`).

    Returns
    -------
    ndarray, shape (..., 3, 3)
        kg·m², in the frame's axes.
    """
    r = np.asarray(rotation, dtype=float)
    return r.T @ np.asarray(inertia, dtype=float) @ r


def moment_about_line(inertia_centroid: np.ndarray, mass: float, centroid: np.ndarray, point, direction) -> float:
    """Moment of inertia about the line through ``point`` along ``direction``: ``dᵀ I_p d / |d|²``.

    Parameters
    ----------
    inertia_centroid, mass, centroid, point
        As :func:`inertia_about` (kg·m², kg, m, m).
    direction : array_like, shape (3,)
        Any non-zero length (only its direction counts).

    Returns
    -------
    float
        kg·m².
    """
    d = unit_direction(direction)
    return float(d @ inertia_about(inertia_centroid, mass, centroid, point) @ d)


def unit_direction(direction) -> np.ndarray:
    """``direction`` (shape (3,), finite, not zero) scaled to unit length without over- or
    underflow: by its largest component first (1e-320 or 1e308 components give a unit vector)."""
    d = np.asarray(direction, dtype=float)
    d = d / np.max(np.abs(d))
    return d / np.linalg.norm(d)


@dataclass(frozen=True, eq=False)
class Reference:
    """The inertia about a chosen point, in a chosen frame, about a chosen line (SI).

    Attributes
    ----------
    about_point : ndarray, shape (3,) or None
        m, part (assembly) coordinates.
    inertia_about_point : ndarray, shape (3, 3) or None
        kg·m², about ``about_point``, part axes.
    frame_rotation_deg : ndarray, shape (3,) or None
        Rx, Ry, Rz, degrees, of the frame every tensor is shown in.
    frame_axes : ndarray, shape (3, 3) or None
        R = Rz·Ry·Rx: its columns are the frame's axes in part coordinates.
    axis_point : ndarray, shape (3,) or None
        m, a point of the line.
    axis_direction : ndarray, shape (3,) or None
        Unit, part axes.
    axis_moment : float or None
        kg·m², about the line.
    """

    about_point: np.ndarray | None = None
    inertia_about_point: np.ndarray | None = None
    frame_rotation_deg: np.ndarray | None = None
    frame_axes: np.ndarray | None = None
    axis_point: np.ndarray | None = None
    axis_direction: np.ndarray | None = None
    axis_moment: float | None = None

    def shown(self, tensor: np.ndarray) -> np.ndarray:
        """``tensor`` (part axes, kg·m²) in the frame of ``frame_axes`` (unchanged without one)."""
        return tensor if self.frame_axes is None else in_frame(tensor, self.frame_axes)

    def to_dict(self) -> dict:
        """The JSON keys (SI, unit suffixes): ``frame_rotation_deg``, ``about_point_m``,
        ``inertia_about_point_kg_m2`` (in the frame), ``axis_line``; only those asked for."""
        out: dict = {}
        if self.frame_rotation_deg is not None:
            out["frame_rotation_deg"] = self.frame_rotation_deg.tolist()
            out["frame_convention"] = "tensors in the frame whose axes are the columns of R = Rz·Ry·Rx: Rᵀ I R"
        if self.about_point is not None and self.inertia_about_point is not None:
            out["about_point_m"] = self.about_point.tolist()
            out["inertia_about_point_kg_m2"] = self.shown(self.inertia_about_point).tolist()
        if self.axis_point is not None and self.axis_direction is not None:
            out["axis_line"] = {
                "point_m": self.axis_point.tolist(),
                "direction": self.axis_direction.tolist(),
                "moment_kg_m2": self.axis_moment,
            }
        return out


def reference(
    inertia_centroid: np.ndarray,
    mass: float,
    centroid: np.ndarray,
    *,
    about=None,
    frame_deg=None,
    axis_point=None,
    axis_direction=None,
) -> Reference:
    """The inertia about ``about``, the frame of ``frame_deg`` and the moment about a line.

    Parameters
    ----------
    inertia_centroid, mass, centroid
        As :func:`inertia_about`: kg·m² (3, 3) about the centroid, kg, m (3,).
    about : array_like, shape (3,), optional
        m.
    frame_deg : array_like, shape (3,), optional
        Rx, Ry, Rz, degrees (:func:`~meshtumble.core.inertia.rotation_from_deg`).
    axis_point : array_like, shape (3,), optional
        m; with ``axis_direction`` (shape (3,), non-zero).

    Returns
    -------
    Reference
    """
    out: dict = {}
    if about is not None:
        out["about_point"] = np.asarray(about, dtype=float)
        out["inertia_about_point"] = inertia_about(inertia_centroid, mass, centroid, out["about_point"])
    if frame_deg is not None:
        out["frame_rotation_deg"] = np.asarray(frame_deg, dtype=float)
        out["frame_axes"] = rotation_from_deg(out["frame_rotation_deg"])
    if axis_point is not None and axis_direction is not None:
        out["axis_point"] = np.asarray(axis_point, dtype=float)
        out["axis_direction"] = unit_direction(axis_direction)
        out["axis_moment"] = moment_about_line(inertia_centroid, mass, centroid, out["axis_point"], axis_direction)
    return Reference(**out)
