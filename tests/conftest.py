"""Tests run without a display or GPU: force matplotlib's file-only backend."""

import os

os.environ.setdefault("MPLBACKEND", "Agg")
