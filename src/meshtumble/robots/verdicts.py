"""A row's verdict in words: whether the declared inertial agrees with its geometry's and, when
it does not, the likely cause (products' sign, a tensor about the link origin, a unit slip, a
placeholder)."""

from __future__ import annotations

import numpy as np

from ..core.inertia import parallel_axis
from ..core.primitives import relative_frobenius

#: agreement: mass within 1 %, centre of mass within 5 % of the link's radius of gyration,
#: tensor within 5 % (relative Frobenius norm); "roughly" within five times those
MASS_RTOL, COM_RTOL, INERTIA_RTOL = 0.01, 0.05, 0.05
ROUGHLY = 5.0


def verdict(row) -> str:
    """The sentence of a :class:`~meshtumble.robots.audit.LinkAudit` row."""
    declared, computed = row.link.inertial, row.computed
    if computed is None:
        return f"not computed: {row.reason}"
    if declared is None:
        return "no declared inertial: the computed one is the only one"
    if declared.problem is not None and "NaN" in declared.problem:
        return f"declared inertial unusable ({declared.problem}); replace it with the computed one"
    gyration = float(np.sqrt(max(np.trace(computed.inertia), 0.0) / (2.0 * computed.mass)))
    e = row.errors
    checks = (
        ("mass", abs(e["mass_rel_error"] or 0.0), MASS_RTOL),
        ("centre of mass", e["com_error_m"] / max(gyration, 1e-300), COM_RTOL),
        ("tensor", e["inertia_rel_error"], INERTIA_RTOL),
    )
    off = [name for name, value, tol in checks if value > tol]
    far = [name for name, value, tol in checks if value > ROUGHLY * tol]
    invalid = f"; the declared tensor is invalid ({declared.problem})" if declared.problem else ""
    if not off:
        return "agrees" + invalid
    cause = likely_cause(declared, computed)
    words = ("disagrees" if far else "roughly agrees") + f" ({', '.join(far or off)} off)"
    return words + (f": {cause}" if cause else "") + invalid


def likely_cause(declared, computed) -> str | None:
    """A cause the numbers point to, or None."""
    d, c = declared.inertia, computed.inertia
    flipped = d * (2 * np.eye(3) - 1)  # the products' signs turned
    if np.any(np.abs(d - np.diag(np.diag(d))) > 0) and relative_frobenius(c, flipped) <= INERTIA_RTOL:
        return "its products of inertia have the opposite sign (written +∫xy dm, not the tensor's −∫xy dm)"
    about_origin = parallel_axis(c, computed.mass, computed.com)
    if relative_frobenius(about_origin, d) <= INERTIA_RTOL < relative_frobenius(c, d):
        return "its tensor is about the link origin, not the centre of mass"
    ratio = float(np.trace(c)) / max(float(np.trace(d)), 1e-300)  # geometry's over declared
    for factor, unit in ((1e6, "mm"), (1e4, "cm")):
        if 0.5 < ratio / factor < 2.0:
            return (
                f"the geometry's tensor is ~{factor:g}× the declared one: a length unit slip "
                f"(meshes in {unit} read as metres? <mesh scale> converts them)"
            )
    if 0.5 < ratio * 1e6 < 2.0:
        return "the geometry's tensor is ~1e-6× the declared one: a length unit slip (a scale of 0.001 too many?)"
    if np.allclose(d, d[0, 0] * np.eye(3)) and relative_frobenius(c, d) > INERTIA_RTOL:
        return "a placeholder tensor (three equal moments, no products)"
    if relative_frobenius(np.diag(np.diag(c)), c) > INERTIA_RTOL and np.count_nonzero(d - np.diag(np.diag(d))) == 0:
        return "the declared tensor has no products though the geometry's axes are not the link's"
    return None
