"""The work a STEP file asks of OpenCASCADE, bounded from its entities before it is translated.

A ``CLOSED_SHELL`` that lists one face 200 000 times (815 kB) kept ``STEPCAFControl``'s
translation busy for over a minute (found by a hostile try-out). A shell lists each face once (a
face bounds a solid from one side), so a face listed again is refused, and so are more face
references, over all shells, than :data:`meshtumble.cad.MAX_FACES`, before the translation starts.
"""

from __future__ import annotations

from pathlib import Path

from ..errors import MeshtumbleError


def shells(model) -> list:
    """The shells (``CONNECTED_FACE_SET`` and its kinds: closed and open shells) of ``model``."""
    from OCP.StepShape import StepShape_ConnectedFaceSet

    entities = model.Entities()
    entities.SelectType(StepShape_ConnectedFaceSet.get_type_descriptor_s(), True)
    found = []
    entities.Start()
    while entities.More():
        found.append(entities.Value())
        entities.Next()
    return found


def check_workload(path: Path, model, max_faces: int) -> None:
    """Refuse a STEP file whose shells list a face twice, or list more than ``max_faces`` faces.

    Raises
    ------
    MeshtumbleError
        ``"<path>: a shell lists one face <n> times ..."`` or ``"<path>: its shells list <n> faces,
        more than ..."``.
    """
    total = 0
    for shell in shells(model):
        count = shell.NbCfsFaces()
        total += count
        if total > max_faces:
            raise MeshtumbleError(
                f"{path}: its shells list more than {max_faces} faces, the most one file may hold (refused before "
                f"OpenCASCADE translates it)"
            )
        faces = [shell.CfsFacesValue(i) for i in range(1, count + 1)]  # one Python object per entity
        distinct = len({id(face) for face in faces})
        if distinct < count:
            raise MeshtumbleError(
                f"{path}: a {shell.DynamicType().Name().removeprefix('StepShape_')} lists {count} faces of which "
                f"only {distinct} distinct: a shell lists each face once (not a valid solid; refused before "
                f"OpenCASCADE translates it)"
            )
