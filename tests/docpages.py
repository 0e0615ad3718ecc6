"""What the documentation tests share: the docs folder and the runner of a page's code blocks
(the one the docs build uses for the tutorial's pictures, ``docs/hooks/study_pictures.py``)."""

from __future__ import annotations

import importlib.util
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
DOCS = ROOT / "docs"


def _hook():
    spec = importlib.util.spec_from_file_location("study_pictures", DOCS / "hooks" / "study_pictures.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


HOOK = _hook()
code_blocks = HOOK.code_blocks
run_page = HOOK.run_page
