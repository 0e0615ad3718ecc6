"""One registry type for every table a user can extend.

Readers (:data:`meshtumble.readers.READERS`), shapes (:data:`meshtumble.shapes.SHAPES`),
integration methods (:data:`meshtumble.dynamics.methods.METHODS`), run writers
(:data:`meshtumble.writers.WRITERS`), export formats (:data:`meshtumble.exports.FORMATS`) and
the files a shape can be written as (:data:`meshtumble.shapes.export.SHAPE_WRITERS`) and what an
open surface can be taken as (:data:`meshtumble.geometry.surfaces.SURFACE_METHODS`) are each a
:class:`Registry`: a read-only mapping, name → entry, in registration order, extended by
:meth:`Registry.register`. Every registry follows the same rules:

- ``register(name, item, *, replace=False)`` adds ``item`` and returns it;
- a name that is taken, an empty name or an entry of the wrong kind is a programmer's mistake:
  a :class:`ValueError` (``replace=True`` replaces an entry on purpose);
- :meth:`Registry.lookup` is the one refusal of a user's unknown name: a one-line
  :class:`~meshtumble.errors.MeshtumbleError` naming the option and the choices.

Each registry's built-in entries are listed in its module's docstring (a test checks it).
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Mapping
from typing import Generic, TypeVar

from .errors import MeshtumbleError

__all__ = ["Registry", "named"]

T = TypeVar("T")


def _same(name: str) -> str:
    return name


def named(name: str, item: object) -> None:
    """A ``check`` for entries that carry their own ``name``: it must be the name registered."""
    if getattr(item, "name", name) != name:
        raise ValueError(f"{name!r}: the entry is named {getattr(item, 'name', None)!r}")


class Registry(Mapping[str, T], Generic[T]):
    """Named entries of one kind, in the order they were registered.

    Parameters
    ----------
    kind : str
        What an entry is, for messages (``"reader"``, ``"export format"``).
    entry_type : type or tuple of type, optional
        The type every entry must be (checked by :meth:`register`).
    key : callable, optional
        ``key(name) -> str``: the name as stored and looked up (e.g. lower case); identity by
        default.
    check : callable, optional
        ``check(key, item)``: further checks of an entry (``key`` is the name as stored), raising
        :class:`ValueError`.
    """

    def __init__(
        self,
        kind: str,
        entry_type: type | tuple[type, ...] | None = None,
        *,
        key: Callable[[str], str] = _same,
        check: Callable[[str, T], None] | None = None,
    ) -> None:
        self.kind = kind
        self._type = entry_type
        self._key = key
        self._check = check
        self._entries: dict[str, T] = {}

    def register(self, name: str, item: T, *, replace: bool = False) -> T:
        """Add ``item`` as ``name``; return ``item``.

        Raises
        ------
        ValueError
            If ``name`` is not a non-empty string, ``item`` is not of the registry's entry type,
            or ``name`` is taken (unless ``replace``).
        """
        key = self._key(name) if isinstance(name, str) else ""
        if not key.strip():
            raise ValueError(f"a {self.kind} needs a non-empty name, not {name!r}")
        if self._type is not None and not isinstance(item, self._type):
            raise ValueError(f"{self.kind} {name!r}: expected {_type_names(self._type)}, not {type(item).__name__}")
        if self._check is not None:
            self._check(key, item)
        if key in self._entries and not replace:
            raise ValueError(f"{self.kind} {name!r} is registered already (replace=True replaces it)")
        self._entries[key] = item
        return item

    def unregister(self, name: str) -> T:
        """Remove ``name`` and return its entry (``KeyError`` if it is not registered)."""
        return self._entries.pop(self._key(name))

    def lookup(self, name: object, option: str) -> T:
        """The entry of a user's ``name``; a one-line :class:`MeshtumbleError` naming ``option``
        and the choices otherwise."""
        entry = self._entries.get(self._key(name)) if isinstance(name, str) else None
        if entry is None:
            raise MeshtumbleError(f"{option} {name!r}: choose from {', '.join(self._entries)}")
        return entry

    def __getitem__(self, name: str) -> T:
        return self._entries[self._key(name)]

    def __contains__(self, name: object) -> bool:
        return isinstance(name, str) and self._key(name) in self._entries

    def __iter__(self) -> Iterator[str]:
        return iter(self._entries)

    def __len__(self) -> int:
        return len(self._entries)

    def __repr__(self) -> str:
        return f"Registry({self.kind!r}: {', '.join(self._entries)})"


def _type_names(kind: type | tuple[type, ...]) -> str:
    kinds = kind if isinstance(kind, tuple) else (kind,)
    return " or ".join(k.__name__ for k in kinds)
