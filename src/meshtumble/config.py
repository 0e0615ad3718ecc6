"""Earlier runs' ``config.toml`` read back, and merged with the command line into typed requests.

:func:`read_run_config` reads and checks a config (every value gets the command line's checks,
unknown keys are refused with the nearest known one); :func:`run_request` merges a config and
what the command line gave into one :class:`RunRequest` (part, material, run options), the
command line overriding; :mod:`meshtumble.unchanged` tells whether the part is still
the one the config recorded (``check_part_file``, ``moments_changed``, ``assembly_changed``,
re-exported here). An assembly's config also has an ``[assembly]`` table
(:func:`meshtumble.runconfig.assembly_record`).
Import-light (no numpy): the command line imports it.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from dataclasses import dataclass

from .errors import MeshtumbleError
from .limits import check_number, check_segments, check_symmetry_tol, short_repr
from .materials import Material, part_material
from .options import MAX_RATE, TORQUED_METHOD, RunOptions, check_density
from .requests import DEFAULT_PART, PartSpec, SurfaceMethod, is_assembly_file
from .surfacekeys import SURFACE_KEYS, surface_from_table

#: fields of RunOptions by the type a config file must give them
_NUMBER_FIELDS = ("spin", "perturb", "duration", "dt", "rtol")
_TEXT_FIELDS = ("axis", "method")

#: the keys a config.toml may hold, by table (what :func:`meshtumble.runconfig.run_config` writes)
CONFIG_KEYS = {
    "": ("meshtumble_version", "part", "material", "assembly", "robot", "mass_properties", "simulation"),
    "part": (
        "source",
        "name",
        "units",
        "segments",
        "sha256",
        "material_map",
        "linear_deflection_m",
        "angular_deflection_rad",
        "weld_tol",
        "union",
        *SURFACE_KEYS,
    ),
    "material": ("name", "density_kg_m3"),
    "robot": ("link", "geometry", "package_paths", "material", "material_density_kg_m3", "material_map"),
    "assembly": (
        "parts",
        "materials",
        "densities_kg_m3",
        "files",
        "files_sha256",
        "point_masses",
        "point_masses_kg",
    ),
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
        "torque_body_N_m",
        "torque_inertial_N_m",
        "orbit_altitude_m",
        "damper_inertia_kg_m2",
        "damper_damping_N_m_s",
    ),
}

#: the RunOptions fields of the torques and the damper (written by :func:`torque_table`)
TORQUE_FIELDS = ("torque_body", "torque_inertial", "orbit_altitude", "damper")


def torque_table(options: RunOptions) -> dict:
    """The ``[simulation]`` keys of the torques and damper of ``options`` (SI, unit-suffixed; only
    those given), which :func:`read_run_config` reads back into the same fields."""
    table: dict = {}
    if options.torque_body is not None:
        table["torque_body_N_m"] = [float(x) for x in options.torque_body]
    if options.torque_inertial is not None:
        table["torque_inertial_N_m"] = [float(x) for x in options.torque_inertial]
    if options.orbit_altitude is not None:
        table["orbit_altitude_m"] = float(options.orbit_altitude)
    if options.damper is not None:
        table["damper_inertia_kg_m2"], table["damper_damping_N_m_s"] = (float(x) for x in options.damper)
    return table


def _torque_options(sim: dict, where: str) -> dict:
    """The torque fields of RunOptions from a config's ``[simulation]`` table (type checks; the
    range checks are :meth:`RunOptions.check`'s)."""
    number = (int, float)
    options: dict = {}
    for key, name in (("torque_body_N_m", "torque_body"), ("torque_inertial_N_m", "torque_inertial")):
        value = _typed(sim, key, list, "a list TX, TY, TZ (N·m)", where)
        if value is not None:
            if len(value) != 3 or any(isinstance(v, bool) or not isinstance(v, number) for v in value):
                raise MeshtumbleError(f"{where} {key} = {short_repr(value)}: expected three numbers (N·m)")
            options[name] = tuple(_in(where, check_number, key, v) for v in value)
    altitude = _typed(sim, "orbit_altitude_m", number, "an altitude in m", where)
    if altitude is not None:
        options["orbit_altitude"] = _in(where, check_number, "orbit_altitude_m", altitude)
    inner = _typed(sim, "damper_inertia_kg_m2", number, "an inertia in kg·m²", where)
    damping = _typed(sim, "damper_damping_N_m_s", number, "a damping in N·m·s", where)
    if (inner is None) != (damping is None):
        raise MeshtumbleError(f"{where} a damper needs both damper_inertia_kg_m2 and damper_damping_N_m_s")
    if inner is not None:
        options["damper"] = (
            _in(where, check_number, "damper_inertia_kg_m2", inner),
            _in(where, check_number, "damper_damping_N_m_s", damping),
        )
    return options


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
    For a link of a robot description, ``robot`` is its ``[robot]`` table (the link and how the
    description was read, :mod:`meshtumble.robots.replay`); None otherwise.
    For an assembly's config, ``assembly`` is its ``[assembly]`` table (what each part was made of
    and read from, :func:`meshtumble.runconfig.assembly_record`), and ``density`` is None when it
    recorded no default material; None for a part. ``material_map`` is the ``--material-map``
    a scene file's assembly was read with (None: none). ``deflection`` is the tessellation of a
    part read from a B-rep (linear m, angular rad; None for a mesh or an older config).
    """

    part: str
    units: str | None
    segments: int | None
    material: str | None
    density: float | None
    options: dict
    principal_moments: tuple[float, ...] | None
    symmetry_tol: float | None = None
    sha256: str | None = None
    notes: tuple[str, ...] = ()
    path: str | None = None
    assembly: dict | None = None
    material_map: str | None = None
    deflection: tuple[float, float] | None = None
    weld_tol: float | None = None
    union: bool = False
    surface: SurfaceMethod | None = None
    robot: dict | None = None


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


def read_run_config(path) -> RunConfig:  # noqa: C901, PLR0912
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
    assembly = _table(data, "assembly", path) if "assembly" in data else None
    robot = _table(data, "robot", path) if "robot" in data else None
    for key, table in (
        ("part", part),
        ("material", material),
        ("assembly", assembly or {}),
        ("robot", robot or {}),
        ("simulation", sim),
        ("mass_properties", mass_properties),
    ):
        refuse_unknown_keys(table, CONFIG_KEYS[key], f"{path}: [{key}]")
    if assembly is not None:
        assembly = _assembly_table(assembly, f"{path}: [assembly]")
    number = (int, float)
    source = _typed(part, "source", str, "a file name or built-in shape", f"{path}: [part]")
    if source is None:
        raise MeshtumbleError(f"{path}: [part] source is missing")
    sha256 = _typed(part, "sha256", str, "a sha256 hex digest", f"{path}: [part]")
    if sha256 is not None and not is_sha256(sha256):
        raise MeshtumbleError(f"{path}: [part] sha256 = {short_repr(sha256)}: expected 64 hex digits")
    density = _typed(material, "density_kg_m3", number, "a density in kg/m³", f"{path}: [material]")
    if density is None and assembly is None:  # an assembly's parts may all name their own
        raise MeshtumbleError(f"{path}: [material] density_kg_m3 is missing")
    if density is not None:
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
    options.update(_torque_options(sim, where))
    checked = _in(f"{path}:", lambda: RunOptions(**options).check())  # the command line's checks
    _check_recorded(sim, mass_properties, checked, path)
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
        assembly=assembly,
        material_map=_typed(part, "material_map", str, "a material map", f"{path}: [part]"),
        deflection=_deflection(part, path),
        weld_tol=_weld_tol(part, path),
        union=_union(part, path),
        surface=surface_from_table(part, f"{path}: [part]"),
        robot=None if robot is None else _robot(robot, path),
    )


def _robot(table: dict, path) -> dict:
    """The ``[robot]`` table of a link's run (:mod:`meshtumble.robots.replay`) checked: ``link`` a
    name, ``geometry`` visual or collision, ``package_paths`` a list of ``NAME=DIR``, ``material``
    with ``material_density_kg_m3`` (positive), ``material_map`` text."""
    where = f"{path}: [robot]"
    for key in ("link", "geometry", "material", "material_map"):
        _typed(table, key, str, "text", where)
    if not table.get("link"):
        raise MeshtumbleError(f"{where} link is missing (the link that was tumbled)")
    if table.get("geometry", "visual") not in ("visual", "collision"):
        raise MeshtumbleError(f"{where} geometry = {short_repr(table['geometry'])}: expected visual or collision")
    paths = table.get("package_paths", [])
    if not isinstance(paths, list) or not all(isinstance(p, str) for p in paths):
        raise MeshtumbleError(f"{where} package_paths = {short_repr(paths)}: expected a list of NAME=DIR")
    if ("material" in table) != ("material_density_kg_m3" in table):
        raise MeshtumbleError(f"{where}: material and material_density_kg_m3 go together")
    if "material_density_kg_m3" in table:
        density = _typed(table, "material_density_kg_m3", (int, float), "a density in kg/m³", where)
        _in(where, check_density, density)
    return dict(table)


def _check_recorded(sim: dict, mass_properties: dict, options: RunOptions, path) -> None:
    """Refuse a recorded result that was edited into something the run could not have written: a
    config's results are not settings (the part, the material and ``[simulation]``'s options are).

    ``samples`` must be the count of ``duration`` and ``dt``; ``omega0_part_rad_s`` three finite
    rates within the ``--omega`` bound, ``omega`` itself when that is given; ``mass_kg`` positive
    and finite, ``centroid_m`` three finite numbers, ``principal_axes`` three rows of three."""
    where = f"{path}: [simulation]"
    samples = sim.get("samples")
    if samples is not None and (isinstance(samples, bool) or samples != options.samples):
        raise MeshtumbleError(
            f"{where} samples = {short_repr(samples)}: recorded from duration and dt ({options.samples}), "
            "not settable: change duration or dt"
        )
    omega0 = sim.get("omega0_part_rad_s")
    if omega0 is not None:
        if not _finite_list(omega0, 3) or any(abs(w) > MAX_RATE for w in omega0):
            raise MeshtumbleError(f"{where} omega0_part_rad_s = {short_repr(omega0)}: expected three rates (rad/s)")
        if options.omega is not None and any(
            abs(a - b) > 1e-9 * max(1.0, abs(b)) for a, b in zip(omega0, options.omega)
        ):
            raise MeshtumbleError(
                f"{where} omega0_part_rad_s = {short_repr(omega0)}: recorded, not settable: set omega instead"
            )
    where = f"{path}: [mass_properties]"
    for key, count, positive in (("mass_kg", 0, True), ("centroid_m", 3, False)):
        value = mass_properties.get(key)
        ok = _finite_list(value, count) if count else _finite_list([value], 1) and float(value or 0) > 0
        if value is not None and not ok:
            raise MeshtumbleError(
                f"{where} {key} = {short_repr(value)}: recorded by the run, not settable "
                f"({'a positive mass in kg' if positive else 'three finite numbers, m'} expected; "
                "set the material's density or the part instead)"
            )
    axes = mass_properties.get("principal_axes")
    if axes is not None and not (isinstance(axes, list) and len(axes) == 3 and all(_finite_list(r, 3) for r in axes)):
        raise MeshtumbleError(f"{where} principal_axes = {short_repr(axes)}: recorded by the run, not settable")


def _finite_list(value, count: int) -> bool:
    """Whether ``value`` is a list of ``count`` finite numbers (no bools)."""
    return (
        isinstance(value, list)
        and len(value) == count
        and all(not isinstance(v, bool) and isinstance(v, (int, float)) and math.isfinite(v) for v in value)
    )


def _union(part: dict, path) -> bool:
    """The ``[part]`` ``union`` (true or false; absent: false)."""
    value = part.get("union", False)
    if not isinstance(value, bool):
        raise MeshtumbleError(f"{path}: [part] union = {short_repr(value)}: expected true or false")
    return value


def _weld_tol(part: dict, path) -> float | None:
    """The ``[part]`` ``weld_tol`` (a fraction in [0, 1), as ``--weld-tol`` takes it); None if absent."""
    value = part.get("weld_tol")
    if value is None:
        return None
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not 0.0 <= value < 1.0:
        raise MeshtumbleError(f"{path}: [part] weld_tol = {short_repr(value)}: expected a fraction in [0, 1)")
    return float(value)


def _deflection(part: dict, path) -> tuple[float, float] | None:
    """The ``[part]`` tessellation of a B-rep part (linear m, angular rad), checked; None if absent."""
    values = []
    for key in ("linear_deflection_m", "angular_deflection_rad"):
        value = _typed(part, key, (int, float), "a positive number", f"{path}: [part]")
        if value is not None and not (math.isfinite(value) and value > 0):
            raise MeshtumbleError(f"{path}: [part] {key} = {short_repr(value)}: expected a positive number")
        values.append(value)
    if values == [None, None]:
        return None
    if None in values:
        raise MeshtumbleError(f"{path}: [part] needs both linear_deflection_m and angular_deflection_rad, or neither")
    if not values[1] <= math.pi / 2:  # as --deflection refuses it
        raise MeshtumbleError(f"{path}: [part] angular_deflection_rad = {values[1]!r}: expected at most π/2")
    return float(values[0]), float(values[1])


#: the lists of an ``[assembly]`` table: key -> (element type, what the refusal expects), by
#: the list they run along (the parts, or the point masses)
_ASSEMBLY_LISTS: dict[str, tuple[type | tuple[type, ...], str, str]] = {
    "parts": (str, "names", "parts"),
    "materials": (str, "material names", "parts"),
    "densities_kg_m3": ((int, float), "densities in kg/m³", "parts"),
    "files": (str, "file names", "parts"),
    "files_sha256": (str, "sha256 hex digests (or empty)", "parts"),
    "point_masses": (str, "names", "point_masses"),
    "point_masses_kg": ((int, float), "masses in kg", "point_masses"),
}


def is_sha256(text: str) -> bool:
    """Whether ``text`` is a sha256 hex digest (64 lower-case hex digits)."""
    return len(text) == 64 and all(c in "0123456789abcdef" for c in text)


def _assembly_table(table: dict, where: str) -> dict:
    """The ``[assembly]`` table checked: each key a list of its type, as long as its own list."""
    checked: dict[str, list] = {}
    for key, (kind, what, along) in _ASSEMBLY_LISTS.items():
        value = table.get(key, [])
        if not isinstance(value, list) or any(isinstance(v, bool) or not isinstance(v, kind) for v in value):
            raise MeshtumbleError(f"{where} {key} = {short_repr(value)}: expected a list of {what}")
        if len(value) != len(table.get(along, [])):
            raise MeshtumbleError(f"{where} {key}: {len(value)} entries for {len(table.get(along, []))} {along}")
        checked[key] = value
    for key in ("densities_kg_m3", "point_masses_kg"):
        if not all(math.isfinite(v) and v > 0 for v in checked[key]):
            raise MeshtumbleError(f"{where} {key} = {short_repr(checked[key])}: expected positive numbers")
    for digest in checked["files_sha256"]:
        if digest and not is_sha256(digest):
            raise MeshtumbleError(f"{where} files_sha256: {short_repr(digest)}: expected 64 hex digits")
    return checked


def _is_shape_name(source: str) -> bool:
    from .shapes import SHAPES

    return source.strip().lower() in SHAPES


def material_of_config(config: RunConfig) -> tuple[str | None, str | None]:
    """(material name, density text) that reproduce a config's material: the library name if its
    density is the library's, else the recorded density (``"4510.0 kg/m^3"``), as
    :func:`meshtumble.materials.resolve_material` takes them; (None, None) for an assembly's
    config that recorded no default material."""
    from .materials import find_material

    if config.density is None:
        return None, None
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
    material : Material or None
        Resolved from the library or a density. For an assembly, the default of its parts that
        name none; None when none was given (each part names its own).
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
    material: Material | None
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
    strict: bool = False,
    surface: SurfaceMethod | None = None,
    material_map: str | None = None,
    material: str | None = None,
    density: str | None = None,
    options: Mapping | None = None,
    symmetry_tol: float | None = None,
    deflection=None,
) -> RunRequest:
    """The typed request of one run: ``config`` (if any) with what the command line gave on top.

    A config sets the part, the material and every run option; anything given as well overrides
    it (``--config c.toml --method rk4`` re-runs with RK4). An ``axis`` given without ``omega``
    replaces the config's ω vector. A run with torques or a damper and no method asked for (or
    the default exact one, torque-free only) gets :data:`~meshtumble.options.TORQUED_METHOD`.

    Parameters
    ----------
    config : RunConfig, optional
        An earlier run's config (:func:`read_run_config`).
    source, units, segments, weld_tol, union, strict, surface, material_map, deflection
        The part as given (None: not given): see :class:`~meshtumble.requests.PartSpec`.
    material, density : str, optional
        ``--material`` and ``--density`` as given (:func:`meshtumble.materials.resolve_material`);
        neither is needed for an assembly file (:func:`is_assembly_file`), whose parts name their own.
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
            weld_tol = config.weld_tol if weld_tol is None else weld_tol
            union = union or config.union
            surface = config.surface if surface is None else surface
            recorded_sha256 = config.sha256
            material_map = config.material_map if material_map is None else material_map
            if deflection is None and config.deflection is not None:
                from .requests import Deflection

                deflection = Deflection(*config.deflection)
        if material is None and density is None:
            material, density = material_of_config(config)
        settings = dict(config.options)
        if symmetry_tol is None:
            symmetry_tol = config.symmetry_tol
    given = dict(options or {})
    if "omega" not in given and "axis" in given:
        settings.pop("omega", None)
    merged = {**settings, **given}
    if (
        "method" not in given
        and merged.get("method", "exact") == "exact"
        and RunOptions(**merged).models != ("torque-free",)
    ):
        merged["method"] = TORQUED_METHOD  # the exact solution is torque-free only; none was asked for
    run_options = RunOptions(**merged).check()
    tolerance = check_symmetry_tol(symmetry_tol)
    source = source or DEFAULT_PART
    assembly = (
        is_assembly_file(source) or material_map is not None or (config is not None and config.assembly is not None)
    )
    spec = PartSpec(
        source=source,
        units=units,
        segments=segments,
        weld_tol=weld_tol,
        union=union,
        strict=strict,
        deflection=deflection,
        surface=surface,
    )
    if material_map is not None:
        spec = dataclasses.replace(spec, material_map=material_map)
    return RunRequest(
        part=spec,
        material=None
        if assembly and material is None and density is None
        else part_material(source, material, density),
        options=run_options,
        symmetry_tol=tolerance,
        config=config,
        recorded_sha256=recorded_sha256,
    )


__all__ = [
    "CONFIG_KEYS",
    "TORQUE_FIELDS",
    "RunConfig",
    "RunRequest",
    "is_sha256",
    "material_of_config",
    "read_run_config",
    "refuse_unknown_keys",
    "run_request",
    "torque_table",
]
