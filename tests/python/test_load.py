"""tractionlab.load: the CLI's loader, the CLI's messages (as ScenarioError)."""
import pytest

import tractionlab as tl
from conftest import run_cli


def test_load_paper(paper):
    sc = tl.load(paper)
    assert sc.name == "elhadri-braking"
    assert sc.model == "quarter_car" and sc.wheels == 1
    assert sc.dt == 0.001 and sc.duration == 4.0 and sc.control_rate == 1000.0
    assert sc.controller == "adaptive_smc" and sc.plant == "bullet"
    assert sc.initial_speed == 24.0 and sc.mass == 400.0 and sc.wheel_radius == 0.3
    assert sc.file == str(paper) and sc.from_file and sc.overrides == []


def test_overrides_like_set(paper):
    sc = tl.load(paper, overrides={"initial.speed": 20, "controller.type": "none", "road.mu": [[0, 0.5], [1, 0.7]]})
    assert sc.initial_speed == 20.0 and sc.controller == "none"
    assert sc.overrides == [("initial.speed", "20"), ("controller.type", "none"), ("road.mu", "[[0, 0.5], [1, 0.7]]")]
    # The list and "k=v" forms.
    assert tl.load(paper, overrides=["initial.speed=21"]).initial_speed == 21.0
    assert tl.load(paper, overrides=[("initial.speed", 22.5)]).initial_speed == 22.5


def test_error_in_file_is_the_cli_message(cli, paper, tmp_path):
    bad = tmp_path / "bad.yaml"
    text = paper.read_text().replace("  wheel_radius: 0.3 ", "  wheel_radius: -0.3")
    assert text != paper.read_text()
    bad.write_text(text)
    with pytest.raises(tl.ScenarioError) as e:
        tl.load(bad)
    rc, _, err = run_cli(cli, "check", bad)
    assert rc == 2
    assert str(e.value) == err.strip()
    line = next(i for i, l in enumerate(text.splitlines(), 1) if "wheel_radius: -0.3" in l)
    assert (e.value.file, e.value.line) == (str(bad), line)
    assert e.value.column == text.splitlines()[line - 1].index("-0.3") + 1
    assert e.value.message in err and "wheel_radius" in e.value.message
    assert isinstance(e.value, ValueError)


def test_unknown_key_and_override_errors(cli, paper, tmp_path):
    for ov in ["road.mu=-1", "vehicle.masss=3", "controller.type=nonsense"]:
        with pytest.raises(tl.ScenarioError) as e:
            tl.load(paper, overrides=[ov])
        rc, _, err = run_cli(cli, "check", paper, "--set", ov)
        assert rc == 2
        assert str(e.value) == err.strip(), ov
        assert e.value.message and e.value.message in str(e.value)
        assert e.value.file is not None or e.value.override is not None


def test_missing_file(cli, tmp_path):
    missing = tmp_path / "nope.yaml"
    with pytest.raises(tl.ScenarioError) as e:
        tl.load(missing)
    _, _, err = run_cli(cli, "check", missing)
    assert str(e.value) == err.strip()
    assert (e.value.file, e.value.line, e.value.column) == (str(missing), 1, 1)


def test_load_text(paper):
    sc = tl.load_text(paper.read_text(), "mem.yaml", {"initial.speed": 10})
    assert sc.file == "mem.yaml" and not sc.from_file and sc.initial_speed == 10.0
    with pytest.raises(tl.ScenarioError) as e:
        tl.load_text("name: x\n", "mem.yaml")
    assert e.value.file == "mem.yaml"
