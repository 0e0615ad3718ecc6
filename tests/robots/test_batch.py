"""``batch`` on a folder of robot descriptions: one row per link, the descriptions' meshes not
rows of their own, a resumed batch keeping them."""

from __future__ import annotations

import csv
import shutil
from pathlib import Path

import pytest

from meshtumble.batch.run import BatchOptions, run_batch
from meshtumble.robots import audit_description

DATA = Path(__file__).parents[1] / "data" / "robots"


def test_batch_rows_per_link(tmp_path):
    folder = tmp_path / "robots"
    shutil.copytree(DATA / "allegro", folder / "allegro")
    (folder / "bad.urdf").write_text('<robot name="b"><link name="a"/><link name="a"/></robot>')
    (folder / "other.xml").write_text("<config/>")  # not a description: not walked
    out = str(tmp_path / "table.csv")
    summary = run_batch([str(folder)], BatchOptions(), out, workers=1)
    rows = list(csv.DictReader(open(out)))
    links = [r for r in rows if r["file"].endswith("right_hand.xml")]
    _, audited, _ = audit_description(folder / "allegro" / "right_hand.xml")
    assert [r["link"] for r in links] == [a.link.name for a in audited]
    for row, audit in zip(links, audited):
        assert float(row["computed.mass_kg"]) == pytest.approx(audit.computed.mass, rel=1e-12)
    (bad,) = [r for r in rows if r["file"].endswith("bad.urdf")]
    assert bad["status"] == "refused" and "defined twice" in bad["error"]
    assert not any(r["file"].endswith(".stl") for r in rows)
    assert summary.ok == len(links) and summary.refused == 1
    again = run_batch([str(folder)], BatchOptions(), out, workers=1)
    assert again.analyzed == 0 and again.kept == 2
    assert len(list(csv.DictReader(open(out)))) == len(rows)
