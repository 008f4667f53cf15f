"""The study's report page (scripts/report/study_report.py): written by `holotrack study`, self-contained (dygraphs
inlined, nothing fetched), and its embedded data are summary.csv's numbers, read here with the csv module."""
import csv
import json
import os
import pathlib
import re
import subprocess

import pytest

SOURCE = pathlib.Path(os.environ.get("HOLOTRACK_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))


def test_the_report_page_carries_the_summary(tmp_path):
    cli = os.environ.get("HOLOTRACK_CLI")
    if not cli or not os.path.exists(cli):
        pytest.fail("HOLOTRACK_CLI is not set: run this test through ctest, which sets it")
    study = tmp_path / "s.yaml"
    study.write_text(f"scenario: {SOURCE / 'examples' / 'thesis' / 'scleronomic_experiment.yaml'}\n"
                     "method: sqp_a090\nset: [task.duration_s=2]\nalpha: [0.2, 0.9]\nseeds: 3\n"
                     "plant:\n  latency_s: {uniform: [0, 0.02]}\n")
    subprocess.run([cli, "study", str(study), "--out", str(tmp_path / "out"), "--jobs", "2"], check=True,
                   stdout=subprocess.DEVNULL)
    page = (tmp_path / "out" / "report.html").read_text()
    assert "Dygraph" in page, "dygraphs must be inlined (libjs-dygraphs)"
    assert not re.search(r"<script[^>]+src=|<link[^>]+href=\"http", page), "the page must fetch nothing"
    data = json.loads(re.search(r'id="study-data">(.*?)</script>', page, re.S).group(1).replace("<\\/", "</"))
    with open(tmp_path / "out" / "summary.csv") as f:
        summary = list(csv.DictReader(f))
    assert len(data["points"]) == len(summary) == 2
    for shown, row in zip(data["points"], summary):
        for key, value in row.items():
            # Both are the file's decimal text read as a double: equal, not close.
            assert shown[key] == (value if key == "variant" else float(value)), key
    assert data["header"]["runs"] == 6 and data["header"]["method"] == "sqp_a090"
