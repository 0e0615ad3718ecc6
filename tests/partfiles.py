"""Parts written in a test for the geometry stage: STL bytes and files of a soup, the T-junction cube,
the one-line refusal of load_part."""

import numpy as np
import pytest
from cubes import cube_soup
from meshfiles import binary_stl

from meshtumble.core import triangles
from meshtumble.errors import MeshtumbleError
from meshtumble.geometry import load_part


def t_junction_cube_soup():
    """The unit cube with its top face cut at its edge midpoints: the sides meet it in T-junctions."""
    sides = [t for t in cube_soup() if not np.all(t[:, 2] == 1.0)]
    c = np.array([[0, 0, 1], [1, 0, 1], [1, 1, 1], [0, 1, 1]], dtype=float)
    m = 0.5 * (c + np.roll(c, -1, axis=0))
    top = [
        (c[0], m[0], m[3]),
        (c[1], m[1], m[0]),
        (c[2], m[2], m[1]),
        (c[3], m[3], m[2]),
        (m[0], m[1], m[2]),
        (m[0], m[2], m[3]),
    ]
    return np.concatenate([np.array(sides), np.array(top)])


def stl_bytes(soup, header=b"test" + b" " * 76):
    """Binary STL bytes of a soup (n, 3, 3), its corners as float32."""
    return binary_stl(np.asarray(soup, dtype=np.float32), header=header)


def write(path, soup, **kwargs):
    path.write_bytes(stl_bytes(soup, **kwargs))
    return path


def ascii_stl(soup):
    lines = ["solid test"]
    for t in soup:
        lines += ["facet normal 0 0 0", " outer loop"]
        lines += [f"  vertex {x!r} {y!r} {z!r}" for x, y, z in t.tolist()]
        lines += [" endloop", "endfacet"]
    return "\n".join(lines + ["endsolid test", ""])


def refusal(spec, **kwargs) -> str:
    with pytest.raises(MeshtumbleError) as info:
        load_part(spec, **kwargs)
    message = str(info.value)
    assert "\n" not in message
    assert message.startswith(f"{spec}: ")
    return message


def signed_volume(part):
    return triangles.face_integrals(part.vertices, np.zeros(3), faces=part.faces).integrals.volume


def write_obj(path, soup):
    """An OBJ with one vertex per corner (nothing shared), coordinates at float64's full digits."""
    lines = [f"v {x!r} {y!r} {z!r}" for x, y, z in np.asarray(soup, float).reshape(-1, 3).tolist()]
    lines += [f"f {3 * k + 1} {3 * k + 2} {3 * k + 3}" for k in range(len(soup))]
    path.write_text("\n".join(lines) + "\n")
    return path


def noisy_cube_soup(offset=(0.0, 0.0, 0.0)):
    """A 10 mm cube in which every corner at 0 is written as ±1e-16 or 1e-33 in some triangles."""
    soup = cube_soup(size=10.0)
    rng = np.random.default_rng(7)
    noise = rng.choice([0.0, 1e-16, -1e-16, 1e-33], size=soup.shape)
    return np.where(soup == 0.0, noise, soup) + np.asarray(offset)
