"""tractionlab.env.BrakingEnv: the Gymnasium API, without Gymnasium installed."""
import numpy as np
import pytest

from tractionlab import env as tenv


def policy(obs):
    """A crude slip controller on the observation: full brake below 15 % slip, release above."""
    return np.array([1.0 if obs[0] < 0.15 else 0.0], dtype=np.float32)


def episode(e, seed, steps=400):
    obs, info = e.reset(seed=seed)
    out = [(obs.copy(), 0.0, False, False)]
    for _ in range(steps):
        obs, r, term, trunc, _ = e.step(policy(obs))
        out.append((obs.copy(), r, term, trunc))
        if term or trunc:
            break
    return info, out


def test_same_seed_same_episode():
    e = tenv.BrakingEnv()
    i1, a = episode(e, 7)
    i2, b = episode(e, 7)
    assert i1 == i2
    assert len(a) == len(b)
    for (o1, r1, t1, u1), (o2, r2, t2, u2) in zip(a, b):
        assert np.array_equal(o1, o2) and r1 == r2 and t1 == t2 and u1 == u2
    i3, c = episode(e, 8)
    assert (i3["v0"], i3["mu"]) != (i1["v0"], i1["mu"])
    assert tenv.BrakingEnv().reset(seed=7)[1] == i1  # another instance, the same draw


def test_draws_in_documented_ranges_and_spaces():
    e = tenv.BrakingEnv(speed_range=(15, 30), mu_range=(0.3, 1.0))
    assert e.action_space.shape == (1,) and e.observation_space.shape == (4,)
    for seed in range(5):
        obs, info = e.reset(seed=seed)
        assert 15 <= info["v0"] <= 30 and 0.3 <= info["mu"] <= 1.0
        assert e.observation_space.contains(obs) and obs.dtype == np.float32
        # At rest on the brake pedal-free start: no slip, r w = v = v0.
        assert obs[0] == pytest.approx(0.0, abs=1e-6)
        assert obs[2] == pytest.approx(info["v0"] / 30, rel=1e-6)
    a = e.action_space.sample()
    assert e.action_space.contains(a)


def test_reward_is_the_documented_function():
    e = tenv.BrakingEnv()
    obs, _ = e.reset(seed=3)
    v_prev = e.sim.state.v
    for k in range(300):
        obs, r, term, trunc, info = e.step([0.6])
        decel = (v_prev - info["v"]) / 0.001
        v_prev = info["v"]
        lock = info["v"] > e.scenario.stop_speed and e.sim.wheels[0].speed < 0.01 * info["v"]
        expect = -abs(float(obs[0]) - 0.15) / 0.1 + 0.5 * decel / 9.81 - 2.0 * lock
        assert r == pytest.approx(expect, rel=1e-9, abs=1e-9)
        assert info["brake_torque"] == pytest.approx(0.6 * 2500)


def test_full_brake_locks_and_stops():
    """Full brake (2500 N m > mu F_z r = 1177 N m): the wheel locks (the lock penalty), the
    wheel slides and the car stops: terminated, from 10-12 m/s in well under the 6 s."""
    e = tenv.BrakingEnv(speed_range=(10, 12), mu_range=(0.8, 1.0))
    e.reset(seed=1)
    locked = 0
    for k in range(6000):
        obs, r, term, trunc, info = e.step(np.array([1.0]))
        locked += info["lock"]
        if term or trunc:
            break
    assert term and not trunc
    assert locked > 100  # ticks with the lock penalty
    assert obs[0] == pytest.approx(1.0, abs=0.02)  # s = (v - 0) / v: the wheel stands still
    # A locked wheel on mu ~ 0.8-1 decelerates the wheel's 400 kg at roughly mu_slide g:
    # 10-12 m/s stop in 1-3 s.
    assert 1.0 < info["t"] < 3.0


def test_gymnasium_base_when_importable():
    if tenv.HAVE_GYMNASIUM:
        import gymnasium

        assert isinstance(tenv.BrakingEnv(), gymnasium.Env)
    else:
        assert tenv.BrakingEnv.__mro__[1] is object
        box = tenv.Box([0.0], [1.0])
        box.seed(0)
        assert box.contains(box.sample()) and not box.contains(np.array([2.0], dtype=np.float32))


def test_step_before_reset():
    with pytest.raises(RuntimeError):
        tenv.BrakingEnv().step([0.0])
