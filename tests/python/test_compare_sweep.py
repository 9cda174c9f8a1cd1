"""compare and sweep from Python: the CLI's commands, the CLI's folders."""
import json

import numpy as np
import pytest

import tractionlab as tl
from conftest import run_cli


def test_compare_is_the_cli_compare(cli, paper, tmp_path):
    sc = tl.load(paper, {"sim.duration": 2.0})
    c = tl.compare(sc, tmp_path / "py", plots=False)
    rc, _, err = run_cli(cli, "compare", paper, "--set", "sim.duration=2.0", "--out", tmp_path / "cli", "--no-plots", "--quiet")
    assert c.exit_code == rc
    assert set(c.runs) == {"on", "off"}
    for sub in ["on", "off"]:
        for f in ["summary.json", "timeseries.csv"]:
            assert (tmp_path / "py" / sub / f).read_bytes() == (tmp_path / "cli" / sub / f).read_bytes()
    assert c.table == json.loads((tmp_path / "cli" / "comparison.json").read_text())
    # ABS on keeps the wheel rolling; off it locks (slip 1).
    assert c.runs["on"]["w0_slip"].max() < 0.5 and c.runs["off"]["w0_slip"].max() > 0.99


def test_compare_controllers(paper, tmp_path):
    c = tl.compare(tl.load(paper, {"sim.duration": 1.5}), tmp_path / "c", controllers=["adaptive_smc", "none"], plots=False)
    assert set(c.runs) == {"adaptive_smc", "none"}


def test_sweep_is_the_cli_sweep(cli, paper, tmp_path):
    sc = tl.load(paper, {"sim.duration": 1.5})
    s = tl.sweep(sc, tmp_path / "py", grid={"road.mu": [0.4, 0.8]}, jobs=1, plots=False)
    rc, _, err = run_cli(cli, "sweep", paper, "--set", "sim.duration=1.5", "--grid", "road.mu=0.4,0.8", "-j", "1",
                         "--no-plots", "--quiet", "--out", tmp_path / "cli")
    assert s.exit_code == rc == 0, err
    assert (tmp_path / "py" / "sweep.csv").read_text() == (tmp_path / "cli" / "sweep.csv").read_text()
    assert list(s.table["road.mu"]) == [0.4, 0.8]
    assert len(s.table["stopping_distance_m"]) == 2


def test_sweep_bad_axis_is_an_error(paper, tmp_path):
    with pytest.raises(tl.CommandError) as e:
        tl.sweep(tl.load(paper), tmp_path / "bad", grid={"road.mu": "1:0"}, jobs=1)
    assert e.value.exit_code == 2
    assert not (tmp_path / "bad" / "manifest.json").exists()


def test_compare_needs_a_file(paper, tmp_path):
    with pytest.raises(ValueError, match="load_text"):
        tl.compare(tl.load_text(paper.read_text()), tmp_path / "x")
