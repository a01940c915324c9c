"""The registry's test-only model (src/bindings/registry_probe.hpp): a copy of NewtonEulerQuaternion
under a type of its own, bound by its one line in QCB_BOUND_MODELS and nothing else. Every layer
must give it what the model it copies has, to the bit: its class and stub, simulate with every
method and input kind, the steps, linearize, pickling, the sensors and SensedController; and the
batch engine refuses it by name (its line says it is not batchable)."""
import pathlib
import pickle

import numpy as np
import pytest

import quadcopter as qc
from quadcopter import _core

pytestmark = pytest.mark.skipif(not hasattr(_core, "RegistryProbe"),
                                reason="the module was built without QUADCOPTER_REGISTRY_PROBE (make python sets it)")

P = qc.Params(m=0.55, Ixx=5.1e-3)
RNG = np.random.default_rng(28)


def pair():
    return _core.RegistryProbe(P), qc.NewtonEulerQuaternion(P)


def tilted_state():
    x = qc.euler_to_quaternion_state(np.array([0.1, -0.2, 1.0, 0.3, 0.0, -0.1, 0.3, -0.2, 0.7, 0.4, -0.3, 0.2]))
    return x


def test_its_registry_entry_and_class():
    entry = next(e for e in _core.MODEL_REGISTRY if e["name"] == "RegistryProbe")
    assert entry["cls"] is _core.RegistryProbe and entry["root"] is _core.RegistryProbe
    assert entry["sensors"] and entry["sensed"] and entry["steps"]
    assert not (entry["batch"] or entry["motors"] or entry["wind"]) and entry["lqr"] is None
    probe, nq = pair()
    assert probe.STATE_NAMES == nq.STATE_NAMES and probe.n_states == 13 and probe.n_inputs == 4
    assert probe.NORM_TOLERANCE == nq.NORM_TOLERANCE and probe.params == P
    assert "RegistryProbe" not in qc.__all__  # test-only: not part of the package's API
    stub = (pathlib.Path(qc.__file__).parent / "_core.pyi").read_text()
    body = stub.split("class RegistryProbe:", 1)[1].split("\nclass ", 1)[0]
    for method in ("derivative", "linearize", "hover_state", "derivative_from_wrench", "normalize_state"):
        assert f"def {method}(" in body, method


def test_every_method_equals_the_model_it_copies():
    probe, nq = pair()
    for _ in range(5):
        x = tilted_state() + np.r_[RNG.normal(0, 0.1, 6), 0, 0, 0, 0, RNG.normal(0, 0.5, 3)]
        w = RNG.uniform(500, 700, 4)
        assert np.array_equal(probe.derivative(x, w), nq.derivative(x, w))
        for a, b in zip(probe.linearize(x, w), nq.linearize(x, w)):
            assert np.array_equal(a, b)
        assert np.array_equal(qc.rk4_step(probe, x, w, 1e-3), qc.rk4_step(nq, x, w, 1e-3))
        assert np.array_equal(qc.euler_step(probe, x, w, 1e-3), qc.euler_step(nq, x, w, 1e-3))
        assert np.array_equal(probe.derivative_from_wrench(x, 5.0, (0.01, 0.0, -0.02), 3.0),
                              nq.derivative_from_wrench(x, 5.0, (0.01, 0.0, -0.02), 3.0))
    assert np.array_equal(probe.hover_state((1, 2, 3), 0.4), nq.hover_state((1, 2, 3), 0.4))
    assert np.array_equal(probe.normalize_state(2 * tilted_state()), nq.normalize_state(2 * tilted_state()))
    with pytest.raises(ValueError, match="norm"):
        probe.derivative(2 * tilted_state(), probe.hover_input())
    back = pickle.loads(pickle.dumps(probe))
    assert type(back) is _core.RegistryProbe and back.params == P


@pytest.mark.parametrize("method", ["euler", "rk4", "rk45"] + (["cvode-bdf", "cvode-adams"] if qc.HAS_CVODE else []))
def test_simulate_every_method_and_input_kind(method):
    probe, nq = pair()
    x0 = tilted_state()
    w = probe.hover_input() * np.array([1.01, 0.99, 1.0, 1.0])
    hold = qc.HoverReference((0.0, 0.0, 1.0))
    inputs = {
        "constant": (lambda m: w),
        "callable": (lambda m: (lambda t, x: w * (1 + 0.01 * np.sin(t)))),
        "controller": (lambda m: qc.Se3Controller(P, hold)),
    }
    for kind, make in inputs.items():
        a = qc.simulate(probe, x0, make(probe), t_final=0.2, dt=1e-3, method=method)
        b = qc.simulate(nq, x0, make(nq), t_final=0.2, dt=1e-3, method=method)
        assert a.status == b.status == "success", (kind, a.message)
        assert np.array_equal(a.t, b.t) and np.array_equal(a.x, b.x), kind


def test_sensors_and_the_sensed_controller():
    probe, nq = pair()
    x0 = probe.hover_state((0, 0, 1))
    flights = []
    for model in (probe, nq):
        imu, pos = qc.sensors.Imu(seed=3), qc.sensors.Position(seed=4)
        sensed = qc.sensors.SensedController(model, qc.Se3Controller(P, qc.HoverReference((0, 0, 1.5))), imu, pos)
        tr = qc.simulate(model, x0, sensed, t_final=0.5, dt=1e-3, control_dt=imu.period)
        assert tr.status == "success", tr.message
        flights.append((tr, qc.sensors.Imu(rate=500.0, seed=1).sample(model, tr), sensed.history()))
    (ta, sa, ha), (tb, sb, hb) = flights
    assert np.array_equal(ta.x, tb.x) and np.array_equal(sa.accel, sb.accel) and np.array_equal(sa.gyro, sb.gyro)
    assert np.array_equal(ha[1], hb[1])
    assert abs(ta["z"][-1] - 1.0) > 0.05  # it flew towards the set point


def test_the_batch_engine_names_what_it_flies():
    with pytest.raises(ValueError, match=r"model must be a model class the batch engine flies \(NewtonEuler, "
                                         r"NewtonEulerQuaternion, NewtonEulerQuaternionWithMotors\), got RegistryProbe"):
        qc.rollout(np.zeros((2, 13)), np.zeros((2, 4)), 1e-3, 1, model=_core.RegistryProbe)
