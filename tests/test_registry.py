"""meshtumble.registry: the one registry type, and every registry of the package following it.

The conventions are the module's docstring's: ``register(name, item, *, replace=False)``, a clash
or a wrong entry is a ValueError, a user's unknown name is one line naming the option, and each
registry's built-in entries are listed in its module's docstring."""

from __future__ import annotations

import importlib

import pytest

from meshtumble.errors import MeshtumbleError
from meshtumble.registry import Registry, named


class Entry:
    def __init__(self, name):
        self.name = name


def test_register_adds_in_order_and_refuses_a_clash_unless_replace():
    table: Registry[Entry] = Registry("thing", Entry, key=str.lower, check=named)
    first, second = Entry("b"), Entry("a")
    assert table.register("b", first) is first and table.register("a", second) is second
    assert list(table) == ["b", "a"] and len(table) == 2 and table["B"] is first and "A" in table
    with pytest.raises(ValueError, match=r"^thing 'B' is registered already \(replace=True replaces it\)$"):
        table.register("B", Entry("b"))
    again = Entry("b")
    assert table.register("b", again, replace=True) is again and list(table) == ["b", "a"]
    assert table.unregister("a") is second and list(table) == ["b"]
    with pytest.raises(KeyError):
        table.unregister("a")


@pytest.mark.parametrize(
    "name, item, cause",
    [
        ("", Entry(""), "needs a non-empty name"),
        ("  ", Entry("  "), "needs a non-empty name"),
        (3, Entry(3), "needs a non-empty name"),
        ("x", object(), "expected Entry, not object"),
        ("x", Entry("y"), "the entry is named 'y'"),
    ],
)
def test_a_wrong_entry_is_a_value_error(name, item, cause):
    table: Registry[Entry] = Registry("thing", Entry, check=named)
    with pytest.raises(ValueError, match=cause):
        table.register(name, item)
    assert len(table) == 0  # nothing half-registered


def test_a_users_unknown_name_is_one_line_naming_the_option():
    table: Registry[Entry] = Registry("thing", Entry)
    table.register("a", Entry("a"))
    table.register("b", Entry("b"))
    with pytest.raises(MeshtumbleError) as info:
        table.lookup("c", "--thing")
    assert str(info.value) == "--thing 'c': choose from a, b"
    with pytest.raises(MeshtumbleError, match=r"^--thing None: choose from a, b$"):
        table.lookup(None, "--thing")
    assert table.lookup("a", "--thing").name == "a"


def test_the_mapping_is_read_only():
    table: Registry[int] = Registry("number")
    table.register("one", 1)
    with pytest.raises(TypeError):
        table["two"] = 2  # type: ignore[index]
    assert dict(table) == {"one": 1}


REGISTRIES = [
    ("meshtumble.readers", "READERS"),
    ("meshtumble.shapes", "SHAPES"),
    ("meshtumble.dynamics.methods", "METHODS"),
    ("meshtumble.writers", "WRITERS"),
    ("meshtumble.exports", "FORMATS"),
    ("meshtumble.shapes.export", "SHAPE_WRITERS"),
    ("meshtumble.geometry.surfaces", "SURFACE_METHODS"),
]


@pytest.mark.parametrize("module, name", REGISTRIES)
def test_every_registry_is_one_and_lists_its_entries_in_its_docstring(module, name):
    mod = importlib.import_module(module)
    registry = getattr(mod, name)
    assert isinstance(registry, Registry) and len(registry) > 0
    doc = mod.__doc__ or ""
    missing = [entry for entry in registry if f"``{entry}``" not in doc]
    assert not missing, f"{module}'s docstring does not list {missing}"
    any_name = next(iter(registry))
    with pytest.raises(ValueError, match="registered already"):
        registry.register(any_name, registry[any_name])
