"""Shared by the export tests: the built-in T-handle and a two-material assembly analyzed, MuJoCo's
compiled inertia, and the SDFormat 1.9 schema (tests/exports/data/sdformat-1.9, see its README)
compiled by lxml."""

from __future__ import annotations

from functools import cache
from pathlib import Path

import numpy as np
import pytest
from cubes import cube_soup
from lxml import etree
from partfiles import write

from meshtumble.massprops import analyze_part
from meshtumble.materials import resolve_material
from meshtumble.requests import PartSpec

#: an assembly of two materials, a rotated part and a point mass: products of inertia, an off-origin centroid
ASSEMBLY_TOML = """
name = "bracket"
[units]
length = "mm"

[[part]]
name = "block"
file = "cube.stl"
material = "steel"
translate = [-4, 2, 1]

[[part]]
name = "tab"
file = "small.stl"
material = "al6061"
translate = [12, -3, 4]
rotate_deg = [10, 25, 40]

[[point_mass]]
name = "battery"
mass = "3 g"
at = [5, 8, -2]
"""


@pytest.fixture(scope="session")
def t_handle():
    """The built-in titanium T-handle analyzed (its frame: the article's)."""
    return analyze_part(PartSpec(source="t-handle"), resolve_material("titanium", None))


def write_assembly(folder: Path, toml: str = ASSEMBLY_TOML) -> Path:
    """The cubes ``cube.stl`` (10 mm) and ``small.stl`` (2 mm) and the assembly TOML in ``folder``."""
    write(folder / "cube.stl", cube_soup(size=10.0))
    write(folder / "small.stl", cube_soup(size=2.0))
    path = folder / "bracket.toml"
    path.write_text(toml)
    return path


@pytest.fixture(scope="session")
def assembly(tmp_path_factory):
    """The analysis of :data:`ASSEMBLY_TOML`."""
    return analyze_part(PartSpec(source=str(write_assembly(tmp_path_factory.mktemp("bracket")))), None)


def mujoco_inertia(model, body: int) -> np.ndarray:
    """The inertia tensor (3, 3) of ``body`` about its centre of mass, in body axes, rebuilt from
    MuJoCo's principal moments ``body_inertia`` and their frame ``body_iquat`` (R diag(I) Rᵀ)."""
    import mujoco

    rotation = np.zeros(9)
    mujoco.mju_quat2Mat(rotation, model.body_iquat[body])
    rotation = rotation.reshape(3, 3)
    return rotation @ np.diag(model.body_inertia[body]) @ rotation.T


SCHEMA_DIR = Path(__file__).parent / "data" / "sdformat-1.9"
SCHEMA_URL = "http://sdformat.org/schemas/"

#: the document root: ``<sdf version=...>`` holding models (root.xsd's, without world, actor, light)
ROOT = f"""<?xml version='1.0' encoding='UTF-8'?>
<xsd:schema xmlns:xsd='http://www.w3.org/2001/XMLSchema'>
  <xsd:include schemaLocation='{SCHEMA_URL}types.xsd'/>
  <xsd:include schemaLocation='{SCHEMA_URL}model.xsd'/>
  <xsd:element name='sdf'>
    <xsd:complexType>
      <xsd:choice maxOccurs='unbounded'>
        <xsd:element ref='model'/>
      </xsd:choice>
      <xsd:attribute name='version' type='xsd:string' use='required'/>
    </xsd:complexType>
  </xsd:element>
</xsd:schema>
"""


class _Local(etree.Resolver):
    """``http://sdformat.org/schemas/<file>`` -> the vendored file (by its URL, so each is read once)."""

    def resolve(self, url, pubid, context):
        if url.startswith(SCHEMA_URL):
            return self.resolve_string((SCHEMA_DIR / url.removeprefix(SCHEMA_URL)).read_bytes(), context, base_url=url)
        raise AssertionError(f"the schema asked for {url}: not vendored")


@cache
def sdf_schema() -> etree.XMLSchema:
    """The compiled schema of an SDF model file."""
    parser = etree.XMLParser(no_network=True)
    parser.resolvers.add(_Local())
    return etree.XMLSchema(etree.fromstring(ROOT.encode(), parser, base_url=SCHEMA_URL + "sdf_root.xsd"))


def sdf_schema_errors(path: Path) -> list[str]:
    """The schema's complaints about the SDF file ``path`` (empty: valid)."""
    schema = sdf_schema()
    schema.validate(etree.parse(str(path)))
    return [f"line {e.line}: {e.message}" for e in schema.error_log]


@pytest.fixture(name="mujoco_inertia")
def _mujoco_inertia():
    """:func:`mujoco_inertia`, for the tests."""
    return mujoco_inertia


@pytest.fixture(name="sdf_schema_errors")
def _sdf_schema_errors():
    """:func:`sdf_schema_errors`, for the tests."""
    return sdf_schema_errors


@pytest.fixture(name="write_assembly", scope="session")
def _write_assembly():
    """:func:`write_assembly`, for the tests."""
    return write_assembly
