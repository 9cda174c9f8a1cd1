"""Shared fixtures of the Python tests (run by CTest: tests/CMakeLists.txt sets
PYTHONPATH to the build tree's package, TL_CLI to the CLI and TL_SOURCE_DIR)."""
import os
import subprocess
from pathlib import Path

import pytest

SRC = Path(os.environ.get("TL_SOURCE_DIR", Path(__file__).resolve().parents[2]))
PAPER = SRC / "scenarios" / "paper" / "elhadri-braking.yaml"


@pytest.fixture(scope="session")
def cli():
    path = os.environ.get("TL_CLI", str(SRC / "build" / "src" / "tractionlab"))
    if not os.path.exists(path):
        pytest.skip(f"the CLI {path} is not built (set TL_CLI)")
    return path


@pytest.fixture(scope="session")
def paper():
    return PAPER


def run_cli(cli, *args):
    """The CLI's (exit status, stdout, stderr)."""
    p = subprocess.run([cli, *map(str, args)], capture_output=True, text=True)
    return p.returncode, p.stdout, p.stderr


@pytest.fixture(scope="session")
def paper_cli_run(cli, tmp_path_factory):
    """The CLI's own run of the paper scenario: its folder."""
    out = tmp_path_factory.mktemp("cli") / "paper"
    rc, _, err = run_cli(cli, "run", PAPER, "--out", out, "--quiet")
    assert rc == 0, err
    return out
