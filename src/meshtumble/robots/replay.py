"""A link's run re-run from its ``config.toml``: the ``[robot]`` table that records which link
of the description (``[part] source``, with its sha256) was tumbled and how the description was
read (``--geometry``, ``--package-path``, the mass rule: ``--material``/``--density`` as the
material's name and density, ``--material-map`` as written); ``[part]`` ``weld_tol``/``union``
as for a part. ``simulate --config`` reads the description again with them (anything given on
the command line on top), audits the link and compares its principal moments with the recorded
ones. ``ROS_PACKAGE_PATH`` is read again at the re-run, as at the run. The table is checked
where the config is read (:func:`meshtumble.config.read_run_config`).
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

from ..materials import Material


def robot_record(
    link: str,
    geometry: str | None,
    packages: Mapping[str, Path],
    material: Material | None,
    material_map: str | None,
) -> dict:
    """The ``[robot]`` table of a link's run (keys whose value is None left out: TOML has no null)."""
    record: dict = {"link": link}
    if geometry is not None:
        record["geometry"] = geometry
    if packages:
        record["package_paths"] = [f"{name}={Path(folder).resolve()}" for name, folder in packages.items()]
    if material is not None:
        record["material"] = material.name
        record["material_density_kg_m3"] = float(material.density)
    if material_map is not None:
        record["material_map"] = material_map
    return record


def recorded_material(table: dict) -> Material | None:
    """The material a link's run weighed it with (None: its declared mass)."""
    if "material" not in table:
        return None
    return Material(table["material"], float(table["material_density_kg_m3"]), "the run's config.toml")
