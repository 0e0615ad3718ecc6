"""mkdocs hook: the tutorial's pictures, made by running the tutorial's own code at build time.

The tutorial's Python blocks run in order in one namespace, in a temporary folder; the run folders
its study publishes give ``images/study/<plot>_<axis>.png``. ``tests/docs`` runs the same blocks
through :func:`run_page`, so the page, its pictures and its tests cannot disagree.
"""

from __future__ import annotations

import contextlib
import os
import re
import sys
import tempfile
import types
from pathlib import Path

#: the page whose code makes the pictures, and the plots of each run it shows
TUTORIAL = "tutorial.md"
PLOTS = ("omega", "quaternion")
#: a fenced block of the given language: its code
_BLOCK = r"^```{language}\n(.*?)^```"


def code_blocks(markdown: str, language: str = "python") -> list[str]:
    """The code of every fenced block of ``language`` in ``markdown``, in order."""
    return re.findall(_BLOCK.format(language=language), markdown, flags=re.S | re.M)


@contextlib.contextmanager
def working_in(folder: Path):
    """Run the body with ``folder`` as the working directory."""
    before = os.getcwd()
    os.chdir(folder)
    try:
        yield folder
    finally:
        os.chdir(before)


def run_page(page: Path, folder: Path) -> dict:
    """Run the Python blocks of ``page`` in order in one namespace, in ``folder``; the namespace.

    The namespace is a module's, registered while the blocks run (dataclasses look their module up).
    """
    module = types.ModuleType(f"docs_{page.stem.replace('-', '_')}")
    sys.modules[module.__name__] = module
    try:
        with working_in(folder):
            for number, block in enumerate(code_blocks(page.read_text(encoding="utf-8")), 1):
                exec(compile(block, f"{page.name} (block {number})", "exec"), module.__dict__)
    finally:
        del sys.modules[module.__name__]
    return module.__dict__


def on_files(files, config):
    """Add the tutorial's pictures, made by its code, to the site's files."""
    from mkdocs.structure.files import File

    os.environ.setdefault("MPLBACKEND", "Agg")  # files only: the build needs no display
    with tempfile.TemporaryDirectory(prefix="meshtumble-docs-") as tmp:
        namespace = run_page(Path(config["docs_dir"]) / TUTORIAL, Path(tmp))
        for axis, run in namespace["study"].runs.items():
            for plot in PLOTS:
                content = (Path(tmp) / run.path / f"{plot}.png").read_bytes()  # run.path: relative to tmp
                files.append(File.generated(config, f"images/study/{plot}_{axis}.png", content=content))
    return files
