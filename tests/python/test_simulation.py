"""Simulation: the CLI's loop stepped from Python, and Python controllers."""
import math

import numpy as np
import pytest

import tractionlab as tl
from conftest import SRC, run_cli


class Wrapped:
    """A Python controller that returns the built-in law's commands (one C++ law per wheel)."""

    def __init__(self, scenario):
        self.inner = [tl.builtin_controller(scenario, w) for w in range(scenario.wheels)]
        self.resets = 0
        self.calls = 0

    def reset(self):
        self.resets += 1
        for c in self.inner:
            c.reset()

    def update(self, m):
        self.calls += 1
        return self.inner[m.wheel].update(m)


def test_python_controller_gives_the_builtin_run_byte_for_byte(paper, paper_cli_run):
    sc = tl.load(paper)
    sim = tl.Simulation(sc)
    ctl = Wrapped(sc)
    sim.set_controller(ctl, wheel=0)
    sim.run()
    assert ctl.resets == 1
    assert ctl.calls == 4000  # 4 s at 1 kHz, one call per control tick
    assert sim.csv_text() == (paper_cli_run / "timeseries.csv").read_text()
    assert sim.result().summary == tl.read_run(paper_cli_run).summary


def test_a_number_is_the_brake_torque_like_the_passthrough(cli, paper, tmp_path):
    """controller.type none is the pass-through: brake = clamp(demand, 0, T_max); a
    Python callable returning that number gives the same run."""
    sc = tl.load(paper, {"controller.type": "none"})
    sim = tl.Simulation(sc)
    t_max = sc.max_brake_torque
    sim.set_controller(lambda m: min(max(m.brake_demand, 0.0), t_max))
    sim.run()
    rc, _, _ = run_cli(cli, "run", paper, "--set", "controller.type=none", "--out", tmp_path / "off", "--quiet")
    assert rc == 1  # the paper's lock bound fails without ABS
    assert sim.csv_text() == (tmp_path / "off" / "timeseries.csv").read_text()


def test_per_car_controller_on_the_car(cli, tmp_path):
    """One object registered for the car is called for every wheel (m.wheel 0..3) and,
    returning each wheel's built-in command, gives the CLI's car run byte for byte."""
    car = SRC / "scenarios" / "car" / "straight-dry-abs.yaml"
    sets = {"sim.duration": 0.6}
    sc = tl.load(car, sets)
    assert sc.model == "car" and sc.wheels == 4
    sim = tl.Simulation(sc)
    ctl = Wrapped(sc)
    seen = set()
    orig = ctl.update

    def update(m):
        seen.add(m.wheel)
        return orig(m)

    ctl.update = update
    sim.set_controller(ctl)  # every wheel
    sim.run()
    assert seen == {0, 1, 2, 3} and ctl.resets == 1
    run_cli(cli, "run", car, "--set", "sim.duration=0.6", "--out", tmp_path / "car", "--quiet")
    assert sim.csv_text() == (tmp_path / "car" / "timeseries.csv").read_text()


def test_the_measurement_is_what_the_loop_sees(paper):
    """Each tick's measurement: the wheel's speeds at the start of the tick (the CSV row
    at that time), the driver's demand, the control period."""
    sc = tl.load(paper, {"controller.rate": 250})
    seen = []

    def ctl(m):
        seen.append((m.t, m.v, m.wheel_speed, m.brake_demand, m.dt, m.wheel))
        return tl.Command(brake_torque=m.brake_demand, phase=tl.Phase.Braking)

    sim = tl.Simulation(sc)
    sim.set_controller(ctl, wheel=0)
    sim.run_until(2.0)
    assert abs(sim.t - 2.0) < 1e-9 and not sim.done
    s = sim.series()
    assert len(seen) == 500  # steps 0, 4, ..., 1996 of 1 ms
    for t, v, ws, bd, dt, w in seen:
        k = int(round(t / sc.dt))
        assert s["t"][k] == t
        assert s["w0_speed"][k] == ws  # what the wheel did at that row
        assert abs(v - s["v"][k]) < 1e-12
        assert s["w0_brake_demand"][k + 1] == bd  # the demand of that step (logged with its row)
        assert dt == pytest.approx(0.004) and w == 0
    assert np.all(s["w0_active"][1:] == 1.0)
    last = sim.measurement(0)
    assert last.t == seen[-1][0] and sim.command(0).phase == tl.Phase.Braking
    sim.run()
    assert sim.done
    assert sim.state.v <= sc.stop_speed or abs(sim.t - sc.duration) < 1e-9


def test_step_and_state(paper):
    sc = tl.load(paper)
    sim = tl.Simulation(sc, csv=False)
    assert sim.measurement(0) is None and sim.t == 0.0
    sim.step()
    assert sim.t == pytest.approx(0.001)
    sim.step(9)
    assert sim.t == pytest.approx(0.010)
    st = sim.state
    assert len(st.wheels) == 1 and st.v == pytest.approx(24.0, abs=0.01)
    w = sim.wheels[0]
    # Kinematic slip from the state (docs: (v - r w) / max(|v|, |r w|, 0.01)).
    assert w.slip == pytest.approx((w.ground_speed - w.speed) / max(abs(w.ground_speed), abs(w.speed), 0.01), abs=1e-12)
    assert sim.demand["brake"] == [0.0]
    assert sim.series() == {}
    with pytest.raises(IndexError):
        sim.command(1)


def test_controller_errors(paper):
    sc = tl.load(paper)

    def boom(m):
        if m.t > 0.5:
            raise ZeroDivisionError("in the law")
        return 0.0

    sim = tl.Simulation(sc)
    sim.set_controller(boom)
    with pytest.raises(ZeroDivisionError):
        sim.run()
    with pytest.raises(RuntimeError, match="make a new Simulation"):
        sim.step()

    sim = tl.Simulation(sc)
    sim.set_controller(lambda m: "full")
    with pytest.raises(TypeError, match="expected a tractionlab.Command"):
        sim.step()

    sim = tl.Simulation(sc)
    sim.set_controller(lambda m: {"brake_torque": 1.0, "brakes": 2.0})
    with pytest.raises(ValueError, match="unknown key 'brakes'"):
        sim.step()
    with pytest.raises(IndexError):
        tl.Simulation(sc).set_controller(lambda m: 0.0, wheel=1)


def test_non_finite_command_ends_the_run_with_exit_3(paper):
    sim = tl.Simulation(tl.load(paper), csv=False)
    sim.set_controller(lambda m: math.nan if m.t >= 1.0 else 0.0)
    sim.run()
    r = sim.result()
    assert r.exit_code == 3 and r.status == "non_finite" and "brake torque" in r.message
    assert sim.t == pytest.approx(1.0)


def test_dict_command(paper):
    sim = tl.Simulation(tl.load(paper))
    sim.set_controller(lambda m: {"brake_torque": 100.0, "slip_ref": 0.1, "phase": tl.Phase.Braking})
    sim.step(3)
    c = sim.command(0)
    assert c.brake_torque == 100.0 and c.slip_ref == 0.1 and c.phase == tl.Phase.Braking
    assert list(sim.series()["w0_slip_ref"]) == [0.0, 0.1, 0.1, 0.1]


class SlipPI:
    """docs/python.md's example law, as printed there."""

    def __init__(self, s_ref=0.15, kp=8000.0, ki=2e5):
        self.s_ref, self.kp, self.ki = s_ref, kp, ki

    def reset(self):
        self.torque_i = 0.0

    def update(self, m):
        s = (m.v - m.wheel_speed) / max(m.v, m.wheel_speed, 0.01)
        e = self.s_ref - s
        self.torque_i = min(max(self.torque_i + self.ki * e * m.dt, 0.0), m.brake_demand)
        torque = min(max(self.torque_i + self.kp * e, 0.0), m.brake_demand)
        return tl.Command(brake_torque=torque, drive_torque=m.drive_demand, phase=tl.Phase.Braking, slip_ref=self.s_ref)


def test_the_docs_pi_law(paper):
    """A Python law does what it says: the driver's torque would lock the wheel by 1.4 s
    (ABS off); the PI law keeps it rolling, its slip median at the 0.15 reference while
    the driver brakes (the friction changes at 2.0 s and 2.8 s)."""
    sim = tl.Simulation(tl.load(paper))
    sim.set_controller(SlipPI(), wheel=0)
    sim.run()
    r = sim.result()
    t, s = r["t"], r["w0_slip"]
    w = (t > 1.6) & (t < 3.5)
    assert r.summary["wheel_lock_time_s"] == 0
    assert abs(np.median(s[w]) - 0.15) < 0.005 and s[w].max() < 0.3
    assert np.all(r["w0_brake_torque"] <= r["w0_brake_demand"] + 1e-9)
