"""simulate(): constant, Schedule and callable inputs, errors with the partial result, section 3."""
import numpy as np
import pytest

import quadcopter as qc


def test_constant_input_matches_repeated_steps(model, generic_state):
    w = np.array([630.0, 605.0, 612.0, 640.0])
    traj = qc.simulate(model, generic_state, w, t_final=0.2, dt=1e-3)
    assert traj.ok and traj.t.shape == (201,) and traj.x.shape == (201, 12) and traj.u.shape == (201, 4)
    x = generic_state.copy()
    for _ in range(200):
        x = qc.rk4_step(model, x, w, 1e-3)
    np.testing.assert_allclose(traj.x[-1], x, rtol=1e-14, atol=1e-14)
    assert traj.t[-1] == 0.2
    np.testing.assert_array_equal(traj.u[7], w)


def test_schedule_and_callable_give_identical_trajectories(model):
    sched = qc._core.luukkonen_open_loop_schedule(model.params)
    a = qc.simulate(model, np.zeros(12), sched, t_final=2.0, dt=1e-3)
    b = qc.simulate(model, np.zeros(12), lambda t, x: sched(t), t_final=2.0, dt=1e-3)
    np.testing.assert_array_equal(a.x, b.x)
    np.testing.assert_array_equal(a.u, b.u)


def test_callable_sees_time_and_state(model):
    seen = []

    def u(t, x):
        seen.append((t, x.copy()))
        return model.hover_input() * (1.0 + 0.01 * (x[2] < 0.05))

    traj = qc.simulate(model, np.zeros(12), u, t_final=0.1, dt=0.01)
    assert len(seen) == 10
    assert [s[0] for s in seen] == pytest.approx(np.arange(10) * 0.01)
    np.testing.assert_array_equal(seen[3][1], traj.x[3])


def test_record_every_and_final_time(model):
    traj = qc.simulate(model, model.hover_state(), model.hover_input(), t_final=0.105, dt=0.01, record_every=3)
    assert traj.steps == 11
    np.testing.assert_allclose(traj.t, [0.0, 0.03, 0.06, 0.09, 0.105])
    with pytest.raises(ValueError, match="record_every"):
        qc.simulate(model, np.zeros(12), model.hover_input(), 1.0, 0.01, record_every=0)


def test_euler_method_is_first_order_different(model, generic_state):
    w = np.array([630.0, 605.0, 612.0, 640.0])
    a = qc.simulate(model, generic_state, w, 0.1, 1e-3, method="euler")
    x = generic_state.copy()
    for _ in range(100):
        x = qc.euler_step(model, x, w, 1e-3)
    np.testing.assert_allclose(a.x[-1], x, rtol=1e-14)


def test_infeasible_command_raises_with_partial_trajectory():
    model = qc.NewtonEuler(qc.Params(omega_max=650.0))
    sched = qc.Schedule([0.0, 0.2], [[620.0] * 4, [660.0] * 4])
    with pytest.raises(qc.SimulationError, match="rotor 1") as err:
        qc.simulate(model, np.zeros(12), sched, t_final=1.0, dt=0.01)
    partial = err.value.trajectory
    assert partial.status == "infeasible_input"
    assert partial.t[-1] == pytest.approx(0.2) and partial.t.size == 21
    assert isinstance(err.value, RuntimeError)


def test_euler_singularity_raises_with_partial_trajectory(model):
    x0 = np.zeros(12)
    x0[10] = 3.0  # pitching at 3 rad/s
    with pytest.raises(qc.SimulationError, match="singularity") as err:
        qc.simulate(model, x0, np.zeros(4), t_final=2.0, dt=1e-3)
    assert err.value.trajectory.t[-1] == pytest.approx(np.pi / 6, abs=2e-3)


@pytest.mark.parametrize(
    "kwargs, error, match",
    [
        (dict(dt=0.0), ValueError, "dt"),
        (dict(dt=-0.1), ValueError, "dt"),
        (dict(t_final=float("nan")), ValueError, "t_final"),
        (dict(method="rk5"), ValueError, "valid methods: euler, rk4"),
        (dict(x0=np.zeros(13)), ValueError, r"x0 must have shape \(12,\)"),
        (dict(omega=np.zeros((2, 4))), ValueError, r"omega must have shape \(4,\)"),
        (dict(omega=lambda t, x: np.zeros(3)), ValueError, r"return value must have shape \(4,\)"),
        (dict(omega=lambda t, x: [np.nan] * 4), ValueError, "must be finite"),
    ],
)
def test_bad_arguments(model, kwargs, error, match):
    args = dict(x0=np.zeros(12), omega=model.hover_input(), t_final=0.1, dt=0.01)
    args.update(kwargs)
    with pytest.raises(error, match=match):
        qc.simulate(model, **args)


def test_callable_exceptions_propagate(model):
    def boom(t, x):
        raise KeyError("from the controller")

    with pytest.raises(KeyError, match="from the controller") as info:
        qc.simulate(model, np.zeros(12), boom, 0.1, 0.01)
    tr = info.value.trajectory  # raised by the first sample: the initial state, no input applied
    assert tr.status == "input_error" and tr.t.tolist() == [0.0] and np.isnan(tr.u).all()


def test_schedule_validation():
    with pytest.raises(ValueError, match="strictly increasing"):
        qc.Schedule([0.0, 0.0], np.zeros((2, 4)))
    with pytest.raises(ValueError, match=r"shape \(2, 4\)"):
        qc.Schedule([0.0, 1.0], np.zeros((2, 3)))
    with pytest.raises(ValueError, match=">= 0"):
        qc.Schedule([0.0], [[-1.0, 0, 0, 0]])
    s = qc.Schedule([0.0, 1.0], [[1, 2, 3, 4], [5, 6, 7, 8]])
    np.testing.assert_array_equal(s(0.5), [1, 2, 3, 4])
    np.testing.assert_array_equal(s(1.0), [5, 6, 7, 8])
    np.testing.assert_array_equal(s.times, [0.0, 1.0])


def test_luukkonen_section3_outcomes():
    sc = qc.papers.scenarios.get("luukkonen-open-loop")
    traj = sc.run()
    assert traj.t.size == 20001

    def at(t):
        return traj.x[int(round(t / sc.dt))]

    deg = np.degrees
    assert at(0.5)[2] == pytest.approx(0.10, abs=0.005)  # climbed about 0.1 m
    assert deg(at(1.0)[6] - at(0.5)[6]) == pytest.approx(25.0, abs=1.0)  # roll about 25 deg
    assert at(1.0)[4] < -0.1  # towards -y
    assert deg(at(1.5)[7] - at(1.0)[7]) == pytest.approx(22.0, abs=1.0)  # pitch about 22 deg
    assert at(1.5)[3] > 0.1  # towards +x
    assert deg(at(2.0)[8] - at(1.5)[8]) == pytest.approx(10.0, abs=1.0)  # yaw about 10 deg
    assert at(2.0)[5] < 0  # descending
    with pytest.raises(ValueError, match="valid scenarios: luukkonen-open-loop"):
        qc.papers.scenarios.get("nope")


def test_trajectory_csv_and_column(tmp_path, model):
    traj = qc.simulate(model, np.zeros(12), model.hover_input(), 0.05, 0.01)
    path = tmp_path / "t.csv"
    traj.to_csv(path)
    lines = path.read_text().splitlines()
    assert lines[0] == "t,x,y,z,vx,vy,vz,phi,theta,psi,p,q,r,w1,w2,w3,w4"
    assert len(lines) == 7
    data = np.loadtxt(path, delimiter=",", skiprows=1)
    np.testing.assert_allclose(data[:, 0], traj.t)
    np.testing.assert_array_equal(traj.column("z"), traj.x[:, 2])
    with pytest.raises(ValueError, match="unknown state name"):
        traj.column("w")
