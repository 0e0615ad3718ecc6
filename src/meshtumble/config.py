"""Earlier runs' ``config.toml`` read back, and merged with the command line into typed requests.

:func:`read_run_config` reads and checks a config (every value gets the command line's checks,
unknown keys are refused with the nearest known one); :func:`run_request` merges a config and
what the command line gave into one :class:`RunRequest` (part, material, run options), the
command line overriding; :func:`check_part_file` and :func:`moments_changed` tell whether the part
is still the one the config recorded, as warnings for the caller to print or as a refusal.
Import-light (no numpy): the command line imports it.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass

from .errors import MeshtumbleError
from .materials import Material, resolve_material
from .options import RunOptions, check_density, check_number, check_segments, check_symmetry_tol, short_repr
from .requests import DEFAULT_PART, PartSpec

#: fields of RunOptions by the type a config file must give them
_NUMBER_FIELDS = ("spin", "perturb", "duration", "dt", "rtol")
_TEXT_FIELDS = ("axis", "method")

#: the keys a config.toml may hold, by table (what :func:`meshtumble.runs.run_config` writes)
CONFIG_KEYS = {
    "": ("meshtumble_version", "part", "material", "mass_properties", "simulation"),
    "part": ("source", "name", "units", "segments", "sha256"),
    "material": ("name", "density_kg_m3"),
    "mass_properties": (
        "mass_kg",
        "centroid_m",
        "principal_moments_kg_m2",
        "principal_axes",
        "symmetry",
        "symmetry_tolerance",
    ),
    "simulation": (
        "axis",
        "spin",
        "perturb",
        "omega",
        "duration",
        "dt",
        "method",
        "rtol",
        "omega0_part_rad_s",
        "samples",
    ),
}


def refuse_unknown_keys(table: dict, known, where: str) -> None:
    """Refuse the first key of ``table`` not in ``known``, suggesting the nearest known one."""
    import difflib

    for key in table:
        if key not in known:
            near = difflib.get_close_matches(key, list(known), n=1, cutoff=0.5)
            hint = f" (did you mean {near[0]!r}?)" if near else f" (known: {', '.join(known)})"
            raise MeshtumbleError(f"{where}: unknown key {key!r}{hint}")


@dataclass(frozen=True)
class RunConfig:
    """A ``config.toml`` of an earlier run, checked: what to load and what to simulate.

    ``options`` holds only the :class:`RunOptions` fields the file sets; ``principal_moments``
    are the recorded ones (kg·m², ascending), to tell whether the part still is the same;
    ``symmetry_tol`` the recorded ``--symmetry-tol`` (None in configs older than it); ``path``
    the config file as it was named (messages name it).
    ``part`` is the source as the file names it, resolved against the config's folder when it
    is a relative path that exists there (configs before 0.x stored it relative to where the
    first run started; ``notes`` says so); ``sha256`` the part file's recorded content hash
    (None for a built-in shape or an older config).
    """

    part: str
    units: str | None
    segments: int | None
    material: str | None
    density: float
    options: dict
    principal_moments: tuple[float, ...] | None
    symmetry_tol: float | None = None
    sha256: str | None = None
    notes: tuple[str, ...] = ()
    path: str | None = None


def _table(data: dict, key: str, path) -> dict:
    value = data.get(key, {})
    if not isinstance(value, dict):
        raise MeshtumbleError(f"{path}: [{key}] must be a table")
    return value


def _typed(table: dict, key: str, kinds, what: str, where: str):
    value = table.get(key)
    if value is not None and (isinstance(value, bool) or not isinstance(value, kinds)):
        raise MeshtumbleError(f"{where} {key} = {short_repr(value)}: expected {what}")
    return value


def _in(where: str, check, *args):
    """``check(*args)`` with its refusal prefixed by ``where`` (the file and table)."""
    try:
        return check(*args)
    except MeshtumbleError as exc:
        raise MeshtumbleError(f"{where} {exc}") from None


def read_run_config(path) -> RunConfig:
    """Read and check ``config.toml`` as :func:`run_config` writes it; refusals name the file.

    Every value gets the checks the command line's gets (:meth:`RunOptions.check`,
    :func:`check_segments`, :func:`check_density`); unknown keys are refused with the nearest
    known one suggested."""
    import os

    from .tomlfile import read_toml

    data = read_toml(path)
    refuse_unknown_keys(data, CONFIG_KEYS[""], f"{path}")
    part, material, sim = (_table(data, key, path) for key in ("part", "material", "simulation"))
    mass_properties = _table(data, "mass_properties", path)
    for key, table in (
        ("part", part),
        ("material", material),
        ("simulation", sim),
        ("mass_properties", mass_properties),
    ):
        refuse_unknown_keys(table, CONFIG_KEYS[key], f"{path}: [{key}]")
    number = (int, float)
    source = _typed(part, "source", str, "a file name or built-in shape", f"{path}: [part]")
    if source is None:
        raise MeshtumbleError(f"{path}: [part] source is missing")
    sha256 = _typed(part, "sha256", str, "a sha256 hex digest", f"{path}: [part]")
    if sha256 is not None and (len(sha256) != 64 or any(c not in "0123456789abcdef" for c in sha256)):
        raise MeshtumbleError(f"{path}: [part] sha256 = {short_repr(sha256)}: expected 64 hex digits")
    density = _typed(material, "density_kg_m3", number, "a density in kg/m³", f"{path}: [material]")
    if density is None:
        raise MeshtumbleError(f"{path}: [material] density_kg_m3 is missing")
    density = _in(f"{path}: [material]", check_density, density)
    where = f"{path}: [simulation]"
    options = {}
    for key in _NUMBER_FIELDS:
        options[key] = _typed(sim, key, number, "a number", where)
    for key in _TEXT_FIELDS:
        options[key] = _typed(sim, key, str, "a name", where)
    omega = _typed(sim, "omega", list, "a list wx, wy, wz", where)
    if omega is not None:
        if len(omega) != 3 or any(isinstance(w, bool) or not isinstance(w, number) for w in omega):
            raise MeshtumbleError(f"{where} omega = {short_repr(omega)}: expected three numbers (rad/s)")
        options["omega"] = tuple(_in(where, check_number, "omega", w) for w in omega)
    options = {
        k: (_in(where, check_number, k, v) if k in _NUMBER_FIELDS else v) for k, v in options.items() if v is not None
    }
    _in(f"{path}:", lambda: RunOptions(**options).check())  # the command line's checks
    moments = _typed(mass_properties, "principal_moments_kg_m2", list, "three moments", f"{path}: [mass_properties]")
    if moments is not None:
        if (
            len(moments) != 3
            or any(isinstance(m, bool) or not isinstance(m, number) for m in moments)
            or not all(math.isfinite(m) and m > 0 for m in moments)
        ):
            raise MeshtumbleError(
                f"{path}: [mass_properties] principal_moments_kg_m2 = {short_repr(moments)}: "
                f"expected three positive numbers (kg·m²)"
            )
        moments = tuple(float(m) for m in moments)
    symmetry_tol = _typed(
        mass_properties, "symmetry_tolerance", number, "a relative tolerance", f"{path}: [mass_properties]"
    )
    if symmetry_tol is not None:
        symmetry_tol = _in(f"{path}: [mass_properties]", check_symmetry_tol, symmetry_tol)
    segments = _typed(part, "segments", int, "a whole number", f"{path}: [part]")
    if segments is not None:
        segments = _in(f"{path}: [part]", check_segments, segments, "segments")
    notes = []
    if not os.path.isabs(source) and not _is_shape_name(source):
        beside = os.path.join(os.path.dirname(os.path.abspath(path)), source)
        if os.path.lexists(beside):
            notes.append(
                f"{path}: [part] source {source!r} is relative (a config from an earlier meshtumble); "
                f"read as {beside}, relative to the config's folder"
            )
            source = beside
        else:
            notes.append(
                f"{path}: [part] source {source!r} is relative and not in the config's folder; "
                f"read relative to the current folder"
            )
    return RunConfig(
        part=source,
        units=_typed(part, "units", str, "a length unit", f"{path}: [part]"),
        segments=segments,
        material=_typed(material, "name", str, "a material name", f"{path}: [material]"),
        density=density,
        options=options,
        principal_moments=moments,
        symmetry_tol=symmetry_tol,
        sha256=sha256,
        notes=tuple(notes),
        path=str(path),
    )


def _is_shape_name(source: str) -> bool:
    from .shapes import SHAPES

    return source.strip().lower() in SHAPES


def material_of_config(config: RunConfig) -> tuple[str | None, str | None]:
    """(material name, density text) that reproduce a config's material: the library name if its
    density is the library's, else the recorded density (``"4510.0 kg/m^3"``), as
    :func:`meshtumble.materials.resolve_material` takes them."""
    from .materials import find_material

    try:
        if config.material and find_material(config.material).density == config.density:
            return config.material, None
    except MeshtumbleError:
        pass
    return None, f"{config.density!r} kg/m^3"


@dataclass(frozen=True)
class RunRequest:
    """What one run asks for, typed: the part, its material, the run options.

    Attributes
    ----------
    part : PartSpec
        Which part to load and how.
    material : Material
        Resolved from the library or a density.
    options : RunOptions
        Checked.
    symmetry_tol : float
        Relative tolerance within which principal moments count as equal (checked).
    config : RunConfig or None
        The config this request re-runs, if any.
    recorded_sha256 : str or None
        The part file's content hash the config recorded, when the part comes from the config
        (None for a part named on the command line, a built-in shape or an older config).
    """

    part: PartSpec
    material: Material
    options: RunOptions
    symmetry_tol: float
    config: RunConfig | None = None
    recorded_sha256: str | None = None


def run_request(
    config: RunConfig | None = None,
    *,
    source: str | None = None,
    units: str | None = None,
    segments: int | None = None,
    weld_tol: float | None = None,
    union: bool = False,
    material: str | None = None,
    density: str | None = None,
    options: Mapping | None = None,
    symmetry_tol: float | None = None,
) -> RunRequest:
    """The typed request of one run: ``config`` (if any) with what the command line gave on top.

    A config sets the part, the material and every run option; anything given as well overrides
    it (``--config c.toml --method rk4`` re-runs with RK4). An ``axis`` given without ``omega``
    replaces the config's ω vector.

    Parameters
    ----------
    config : RunConfig, optional
        An earlier run's config (:func:`read_run_config`).
    source, units, segments, weld_tol, union
        The part as given (None: not given): see :class:`~meshtumble.requests.PartSpec`.
    material, density : str, optional
        ``--material`` and ``--density`` as given (:func:`meshtumble.materials.resolve_material`).
    options : mapping, optional
        The :class:`~meshtumble.options.RunOptions` fields given (rad/s, s), ``omega`` a tuple.
    symmetry_tol : float, optional
        ``--symmetry-tol`` as given (relative).

    Raises
    ------
    MeshtumbleError
        One line naming the option at fault: run options first, then the symmetry tolerance,
        then the material.
    """
    settings: dict = {}
    recorded_sha256 = None
    if config is not None:
        if source is None:
            source, units = config.part, units or config.units
            segments = config.segments if segments is None else segments
            recorded_sha256 = config.sha256
        if material is None and density is None:
            material, density = material_of_config(config)
        settings = dict(config.options)
        if symmetry_tol is None:
            symmetry_tol = config.symmetry_tol
    given = dict(options or {})
    if "omega" not in given and "axis" in given:
        settings.pop("omega", None)
    run_options = RunOptions(**{**settings, **given}).check()
    tolerance = check_symmetry_tol(symmetry_tol)
    return RunRequest(
        part=PartSpec(source=source or DEFAULT_PART, units=units, segments=segments, weld_tol=weld_tol, union=union),
        material=resolve_material(material, density),
        options=run_options,
        symmetry_tol=tolerance,
        config=config,
        recorded_sha256=recorded_sha256,
    )


def check_part_file(request: RunRequest, *, allow_changed: bool = False) -> list[str]:
    """Refuse a re-run whose part file's content hash differs from the recorded one.

    Done before anything is loaded or written; nothing to check without a recorded hash.

    Returns
    -------
    list of str
        Warnings for the caller to print: the change, when ``allow_changed`` lets it run.

    Raises
    ------
    MeshtumbleError
        The part file is not a regular file, cannot be read, or changed (without ``allow_changed``).
    """
    recorded = request.recorded_sha256
    if recorded is None:
        return []
    from .readers import check_regular_file
    from .runs import file_sha256

    source = request.part.source
    check_regular_file(source, "mesh file")
    try:
        ours = file_sha256(source)
    except OSError as exc:
        raise MeshtumbleError(f"{source}: cannot read: {exc.strerror or exc}") from None
    if ours == recorded:
        return []
    where = request.config.path if request.config is not None else source
    message = f"{where}: the part {source} changed since the run (sha256 {ours[:12]}…, recorded {recorded[:12]}…)"
    if not allow_changed:
        raise MeshtumbleError(message + "; --allow-changed-part runs it anyway")
    return [f"{message}; running it as --allow-changed-part asks"]


#: principal moments that differ from a config's by more than this (relative) mean another part
MOMENTS_CHANGED_RTOL = 1e-9


def moments_changed(request: RunRequest, principal_moments) -> list[str]:
    """A warning if the part's principal moments (kg·m², ascending) differ from the config's.

    Returns
    -------
    list of str
        Empty without a config, or when the moments agree within :data:`MOMENTS_CHANGED_RTOL`.
    """
    config = request.config
    if config is None or config.principal_moments is None:
        return []
    change = max(abs(r / float(m) - 1) for r, m in zip(config.principal_moments, principal_moments))
    if not change > MOMENTS_CHANGED_RTOL:
        return []
    return [
        f"{config.path}: principal moments differ from the recorded ones by {change:.1e} (relative): "
        f"the part, its units, segments or material changed"
    ]
