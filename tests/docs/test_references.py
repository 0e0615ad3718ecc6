"""The documentation and the code point at each other correctly: every ``docs/<page>.md §N`` that
a docstring, comment or test cites names a page and a numbered section that exist; nothing cites
a file outside the repository; the API reference lists every public module; the nav lists every page."""

from __future__ import annotations

import re
from pathlib import Path

from docpages import DOCS, ROOT

#: "docs/stability.md §3", and the "§4" of "docs/stability.md §3 and §4"
CITATION = re.compile(r"docs/([\w-]+)\.md((?: §\d+(?:,| and)?)+)")
SOURCES = [ROOT / "src", ROOT / "tests", ROOT / "benchmarks"]


def python_files():
    for folder in SOURCES:
        yield from (path for path in folder.rglob("*.py") if "data" not in path.relative_to(ROOT).parts)


def sections(page: Path) -> set[str]:
    return set(re.findall(r"^## (\d+)\. ", page.read_text(encoding="utf-8"), flags=re.M))


def test_every_cited_section_exists():
    cited = 0
    for path in python_files():
        text = path.read_text(encoding="utf-8")
        for page, numbers in CITATION.findall(text):
            target = DOCS / f"{page}.md"
            assert target.is_file(), f"{path}: cites docs/{page}.md, which does not exist"
            for number in re.findall(r"§(\d+)", numbers):
                assert number in sections(target), f"{path}: cites docs/{page}.md §{number}, not a section of it"
                cited += 1
    assert cited >= 45  # the docstrings and tests that cited a physics reference outside the repository


def test_nothing_cites_a_file_outside_the_repository():
    outside = "physics" + ".md"  # the shared notes the docs/ pages replace (spelled so as not to match here)
    for path in python_files():
        assert outside not in path.read_text(encoding="utf-8"), path


def public_modules() -> set[str]:
    src = ROOT / "src"
    names = set()
    for path in (src / "meshtumble").rglob("*.py"):
        parts = list(path.relative_to(src).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts = parts[:-1]
        if not any(part.startswith("_") for part in parts[1:]):
            names.add(".".join(parts))
    return names


def test_the_api_reference_lists_every_public_module_once():
    pages = (DOCS / "api").glob("*.md")
    listed = [name for page in pages for name in re.findall(r"^::: ([\w.]+)$", page.read_text(), flags=re.M)]
    assert len(listed) == len(set(listed))
    assert set(listed) == public_modules()


def test_the_nav_lists_every_page():
    nav = (ROOT / "mkdocs.yml").read_text(encoding="utf-8")
    pages = {str(path.relative_to(DOCS)) for path in DOCS.rglob("*.md")}
    assert pages == set(re.findall(r"([\w/-]+\.md)$", nav, flags=re.M))
