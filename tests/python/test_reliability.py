"""Regression tests of issue 17's defects: errors that unpickle in a process pool (D5), rollout's
upfront check of non-finite rotor speeds (D10), and the argument conversions (strings, masked
arrays, integers too large for C, an empty t_eval, an overflowing allocation, NaN parameters)."""
import math
import multiprocessing
import pickle
from concurrent.futures import ProcessPoolExecutor

import numpy as np
import pytest

import quadcopter as qc


def _simulation_error():
    model = qc.NewtonEuler(qc.Params(omega_max=650.0))
    sched = qc.Schedule([0.0, 0.2], [[620.0] * 4, [660.0] * 4])
    qc.simulate(model, np.zeros(12), sched, t_final=1.0, dt=0.01)


def _rollout_error():
    x0 = np.zeros((2, 12))
    x0[1, 10] = 40.0  # pure pitch rate: theta = 90 deg within 0.05 s
    qc.rollout(x0, np.full((2, 4), 600.0), 1e-3, 100)


def _raised(fn):
    try:
        fn()
    except (qc.SimulationError, qc.RolloutError) as e:
        return e
    raise AssertionError(f"{fn.__name__} did not raise")


def test_run_errors_survive_a_pickle_round_trip():
    sim = _raised(_simulation_error)
    again = pickle.loads(pickle.dumps(sim))
    assert type(again) is qc.SimulationError and str(again) == str(sim)
    assert again.trajectory.status == "infeasible_input" == sim.trajectory.status
    np.testing.assert_array_equal(again.trajectory.x, sim.trajectory.x)
    assert again.trajectory.stats.steps == sim.trajectory.stats.steps
    roll = pickle.loads(pickle.dumps(_raised(_rollout_error)))
    assert type(roll) is qc.RolloutError and list(roll.failed) == [1]


def test_process_pool_workers_report_run_errors():
    # Before the fix the pool's result thread died unpickling SimulationError: Pool.get hung and
    # ProcessPoolExecutor reported BrokenProcessPool.
    ctx = multiprocessing.get_context("spawn")
    with ctx.Pool(1) as pool:
        for fn, err in ((_simulation_error, qc.SimulationError), (_rollout_error, qc.RolloutError)):
            with pytest.raises(err):
                pool.apply_async(fn).get(timeout=60)
    with ProcessPoolExecutor(max_workers=1, mp_context=ctx) as ex:
        with pytest.raises(qc.SimulationError, match="rotor 1") as info:
            ex.submit(_simulation_error).result(timeout=60)
        assert info.value.trajectory.t.size == 21
        with pytest.raises(qc.RolloutError, match="drone 1"):
            ex.submit(_rollout_error).result(timeout=60)


def test_rollout_refuses_non_finite_rotor_speeds_upfront():
    # omega_max is +inf by default, so inf passed the range check and the run failed afterwards.
    with pytest.raises(ValueError, match=r"omega: rotor 1 of drone 0 is inf rad/s, it must be finite"):
        qc.rollout(np.zeros((16, 12)), np.full((16, 4), np.inf), 1e-3, 10)
    per_step = np.full((10, 16, 4), 600.0)
    per_step[7, 3, 2] = np.nan
    with pytest.raises(ValueError, match="rotor 3 of drone 3 at step 7 is nan"):
        qc.rollout(np.zeros((16, 12)), per_step, 1e-3, 10)


@pytest.fixture
def hover(model):
    return model.hover_state(), model.hover_input()


def test_strings_are_not_numbers(model, hover):
    x0, wh = hover
    with pytest.raises(ValueError, match=r"x0 must be an array of numbers, got list \(as an array: dtype <U1\)"):
        qc.simulate(model, ["0"] * 12, wh, t_final=0.1, dt=0.01)
    with pytest.raises(ValueError, match="omega must be an array of numbers"):
        qc.simulate(model, x0, ["600"] * 4, t_final=0.1, dt=0.01)
    with pytest.raises(ValueError, match="must be an array of numbers"):
        qc.simulate(model, x0, wh, t_final=0.1, dt=0.01, method="rk45", t_eval=["0.05"])
    with pytest.raises(ValueError, match="tau_B must be an array of numbers"):
        qc.allocate(model.params, 4.0, ["0", "0", "0"])
    with pytest.raises(ValueError, match="x must be a real numeric array, got dtype <U1"):
        model.derivative(np.array(["0"] * 12), wh)
    # numbers stay accepted in every form: lists of ints, NumPy scalars, bools
    np.testing.assert_array_equal(model.derivative([0] * 12, [np.float32(600)] * 4),
                                  model.derivative(np.zeros(12), np.full(4, 600.0)))


def test_masked_arrays_are_refused(model, hover):
    x0, wh = hover
    masked = np.ma.masked_array(x0, mask=[False] * 11 + [True])
    with pytest.raises(ValueError, match="x0 must not be a masked array"):
        qc.simulate(model, masked, wh, t_final=0.1, dt=0.01)
    with pytest.raises(ValueError, match="omega must not be a masked array"):
        qc.simulate(model, x0, np.ma.masked_array(wh), t_final=0.1, dt=0.01)
    with pytest.raises(ValueError, match="x0 must not be a masked array"):
        qc.rollout(np.ma.masked_array(np.zeros((2, 12))), wh, 1e-3, 1)
    with pytest.raises(ValueError, match="omega must not be a masked array"):
        qc.rollout(np.zeros((2, 12)), np.ma.masked_array(np.tile(wh, (2, 1))), 1e-3, 1)


@pytest.mark.parametrize("kwargs, match", [
    (dict(record_every=2**31), r"record_every must be an integer in \[1, 2147483647\], got 2147483648"),
    (dict(record_every=2**64), "record_every must be an integer in"),
    (dict(method="rk45", max_steps=2**63), r"max_steps must be an integer >= 1, got 9223372036854775808"),
    (dict(method="rk45", max_steps=np.uint64(2**63)), "max_steps must be an integer >= 1"),
])
def test_simulate_integers_too_large_for_c(model, hover, kwargs, match):
    x0, wh = hover
    with pytest.raises(ValueError, match=match):
        qc.simulate(model, x0, wh, t_final=0.1, dt=0.01, **kwargs)


def test_rollout_integers_too_large_for_c(hover):
    _, wh = hover
    x0 = np.zeros((2, 12))
    with pytest.raises(ValueError, match="steps must be an integer >= 0, got 9223372036854775808"):
        qc.rollout(x0, wh, 1e-3, 2**63)
    with pytest.raises(ValueError, match=r"record_every must be an integer >= 1"):
        qc.rollout(x0, wh, 1e-3, 1, record_every=2**63)
    with pytest.raises(ValueError, match=r"threads must be an integer in \[0, 2147483647\]"):
        qc.rollout(x0, wh, 1e-3, 1, threads=2**31)
    with pytest.raises(ValueError, match="record_every must be an integer in"):
        qc.papers.scenarios.get("luukkonen-pd").run(record_every=2**31)


def test_empty_t_eval_is_refused(model, hover):
    x0, wh = hover
    with pytest.raises(ValueError, match=r"t_eval must hold at least one time \(None: the dt grid\), got \[\]"):
        qc.simulate(model, x0, wh, t_final=0.1, dt=0.01, method="rk45", t_eval=[])
    with pytest.raises(ValueError, match="t_eval must hold at least one time"):
        qc.simulate(model, x0, wh, t_final=0.1, method="rk45", t_eval=np.array([]))
    assert qc.simulate(model, x0, wh, t_final=0.1, method="rk45", t_eval=[0.05]).t.tolist() == [0.05]


def test_allocate_never_returns_non_finite_speeds():
    unlimited, limited = qc.Params(), qc.Params(omega_max=700.0)
    for p in (unlimited, limited):
        with pytest.raises(ValueError, match=r"allocate: thrust = 1e\+308 N and tau_B = .* overflow"):
            qc.allocate(p, 1e308, [1e308] * 3)
        with pytest.raises(ValueError, match="thrust = inf must be finite"):
            qc.allocate(p, math.inf, [0.0] * 3)
    # large but representable: the limited rotors saturate, finitely
    a = qc.allocate(limited, 1e300, [1e300] * 3)
    assert np.all(np.isfinite(a.omega)) and np.all(a.omega <= 700.0)
    assert set(a.saturated) == {"thrust", "roll", "pitch", "yaw"}


@pytest.mark.parametrize("field", qc.Params.FIELDS)
def test_params_refuse_nan(field):
    p = qc.Params()
    before = getattr(p, field)
    with pytest.raises(ValueError, match=f"{field} .* is invalid"):
        setattr(p, field, math.nan)
    assert getattr(p, field) == before
    with pytest.raises(ValueError, match=f"{field} .* is invalid"):
        qc.Params(**{field: math.nan})
    with pytest.raises(ValueError, match=f"{field} .* is invalid"):
        p.replace(**{field: math.nan})
