"""docs/examples/paper_slip.py runs headless and draws the figure."""
import os
import subprocess
import sys

from conftest import SRC


def test_paper_slip_example(tmp_path):
    out = tmp_path / "slip.png"
    env = dict(os.environ, MPLBACKEND="Agg")
    p = subprocess.run([sys.executable, str(SRC / "docs" / "examples" / "paper_slip.py"), "--out", str(out)],
                       capture_output=True, text=True, env=env)
    assert p.returncode == 0, p.stderr
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and out.stat().st_size > 10000
    assert "ABS on: mean deceleration" in p.stdout and "ABS off" in p.stdout
