"""Whether a re-run's part is still the one its ``config.toml`` recorded: warnings or a refusal.

:func:`check_part_file` compares content hashes before anything is loaded (the part file, or an
assembly file and each of its parts' files); :func:`moments_changed` and :func:`assembly_changed`
compare what was loaded with what was recorded. Each returns warnings for the caller to print.
Import-light (no numpy).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from .errors import MeshtumbleError

if TYPE_CHECKING:
    from .config import RunRequest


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
    files = [(request.part.source, recorded)]
    assembly = request.config.assembly if request.config is not None else None
    if assembly is not None:  # and the parts' files it reads
        files += [(f, digest) for f, digest in zip(assembly["files"], assembly["files_sha256"]) if digest]
    where = (request.config.path if request.config is not None else None) or request.part.source
    warnings = []
    for source, digest in files:
        message = _file_changed(source, digest, where)
        if message is not None and not allow_changed:
            raise MeshtumbleError(message + "; --allow-changed-part runs it anyway")
        if message is not None:
            warnings.append(f"{message}; running it as --allow-changed-part asks")
    return warnings


def _file_changed(source: str, recorded: str, where: str) -> str | None:
    """What changed about ``source`` since its sha256 was ``recorded``; None if nothing."""
    from .readers import check_regular_file
    from .runconfig import file_sha256

    check_regular_file(source, "mesh file")
    try:
        ours = file_sha256(source)
    except OSError as exc:
        raise MeshtumbleError(f"{source}: cannot read: {exc.strerror or exc}") from None
    if ours == recorded:
        return None
    return f"{where}: the part {source} changed since the run (sha256 {ours[:12]}…, recorded {recorded[:12]}…)"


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


def assembly_changed(request: RunRequest, assembly) -> list[str]:
    """Warnings where a re-run assembly's parts differ from those its config recorded.

    Parameters
    ----------
    request : RunRequest
    assembly : meshtumble.assembly.Assembly or None
        The assembly as loaded again (None for a part).

    Returns
    -------
    list of str
        One line per difference (parts or point masses other than recorded, a part's density);
        empty without an assembly config.
    """
    config = request.config
    if config is None or config.assembly is None or assembly is None:
        return []
    recorded = config.assembly
    names = [c.name for c in assembly.components]
    if names != recorded["parts"]:
        return [f"{config.path}: the assembly's parts are {names}, recorded {recorded['parts']}"]
    warnings = [
        f"{config.path}: part {c.name!r} is {c.material.name} ({c.material.density!r} kg/m³), "
        f"recorded {material} ({density!r} kg/m³)"
        for c, material, density in zip(assembly.components, recorded["materials"], recorded["densities_kg_m3"])
        if c.material.density != density
    ]
    masses = [(m.name, float(m.mass)) for m in assembly.point_masses]
    if masses != list(zip(recorded["point_masses"], recorded["point_masses_kg"])):
        warnings.append(f"{config.path}: the assembly's point masses differ from the recorded ones")
    return warnings
