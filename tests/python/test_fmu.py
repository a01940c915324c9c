"""quadcopter.fmu (issue 33, item 4): FMI 2.0 FMUs of the engine's models, run by fmpy. fmpy's validation
accepts both kinds; fmpy flies the papers' PD scenario (Luukkonen 2011, section 4) through each FMU, with a
sampled (zero-order-hold) PD controller, to 1e-9 of qc.simulate with the same step and method; the
model-exchange FMU's derivatives are the model's to 1e-13 relative; bad values are errors, never crashes.
Each FMU is compiled once per session (about 8-20 s each); skipped when fmpy or a C++ compiler is absent."""
import math
import os
import shutil
import zipfile
from pathlib import Path

import numpy as np
import pytest

import quadcopter as qc
from quadcopter import _core

fmpy = pytest.importorskip("fmpy", reason="fmpy is not installed (pip install 'quadcopter[fmu]')")
if not any(shutil.which(c) for c in ("c++", "g++", "clang++")):
    pytest.skip("no C++ compiler to build FMUs with", allow_module_level=True)

import quadcopter.fmu as qfmu  # noqa: E402
from fmpy import extract, instantiate_fmu, read_model_description, simulate_fmu  # noqa: E402
from fmpy.fmi1 import FMICallException  # noqa: E402
from fmpy.validation import validate_fmu  # noqa: E402
from quadcopter.__main__ import main  # noqa: E402
from quadcopter.fmu import _toolchain  # noqa: E402
from quadcopter.papers import scenarios  # noqa: E402

TOL = 1e-9  # the flights: absolute, on states of order 1 (m, m/s, rad, rad/s); measured: 0 (the same bits)
DTOL = 1e-13  # the derivatives, relative (the same C++ law: measured 0)
WIND = (0.5, -0.3, 0.1)


def _build(tmp, name, **kw):
    try:
        return qfmu.build(out=tmp / name, **kw)
    except qfmu.ToolchainError as e:
        if "SUNDIALS" in str(e):
            pytest.skip(str(e))
        raise


@pytest.fixture(scope="module")
def fmus(tmp_path_factory):
    """The FMUs, each built on first use (one compile per session)."""
    tmp = tmp_path_factory.mktemp("fmus")
    specs = {"ne_cs": dict(model="NewtonEuler", kind="cs"),
             "ne_cvode": dict(model="NewtonEuler", kind="cs", solver="cvode"),
             "neq_cs": dict(model="NewtonEulerQuaternion", kind="cs", motors=True, wind=WIND, step=2.5e-3),
             "neq_me": dict(model="NewtonEulerQuaternion", kind="me", motors=True, wind=WIND)}
    built = {}

    def get(key):
        if key not in built:
            if key == "ne_me":  # through the command line
                out = tmp / "ne_me.fmu"
                assert main(["fmu", "--model", "newton-euler", "--kind", "me", "--out", str(out)]) == 0
                built[key] = out
            else:
                built[key] = _build(tmp, f"{key}.fmu", **specs[key])
        return built[key]
    return get


def _instance(path, kind):
    md = read_model_description(str(path))
    unzipped = extract(str(path))
    fmu = instantiate_fmu(unzipped, md, fmi_type="CoSimulation" if kind == "cs" else "ModelExchange")
    return md, unzipped, fmu, {v.name: v.valueReference for v in md.modelVariables}


@pytest.mark.parametrize("key", ["ne_cs", "ne_me", "ne_cvode", "neq_cs", "neq_me"])
def test_fmpy_s_validation_accepts_it(fmus, key):
    assert validate_fmu(str(fmus(key))) == []


def test_model_description_lists_params_inputs_state_and_imu(fmus):
    md = read_model_description(str(fmus("neq_me")))
    by = {v.name: v for v in md.modelVariables}
    params = [v for v in md.modelVariables if v.causality == "parameter"]
    assert [v.name for v in params][:len(qc.Params.FIELDS)] == list(qc.Params.FIELDS)  # the one field list
    assert [v.name for v in params][len(qc.Params.FIELDS):] == ["wind.x", "wind.y", "wind.z"]
    assert by["m"].unit == "kg" and by["m"].description == "Mass." and by["omega_max"].start == "INF"
    assert by["k"].unit == qc.Params.k.__doc__.rsplit("[", 1)[1].rstrip("]")
    model = qc.NewtonEulerQuaternion(qc.Params(), motors=True, wind=qc.wind.Constant(WIND))
    states = [v.name for v in md.modelVariables if v.causality == "output" and not v.name.startswith("imu.")]
    assert states == list(model.STATE_NAMES)
    assert [v.name for v in md.modelVariables if v.causality == "input"] == ["w1_cmd", "w2_cmd", "w3_cmd", "w4_cmd"]
    assert [float(by[s].start) for s in states] == list(model.hover_state())
    assert [d.variable.name for d in md.derivatives] == [f"der({s})" for s in states]
    assert [d.variable.derivative.name for d in md.derivatives] == states
    assert [o.variable.name for o in md.outputs][-6:] == [f"imu.{s}_{a}" for s in ("accel", "gyro") for a in "xyz"]
    assert md.numberOfEventIndicators == 1 and md.modelExchange and not md.coSimulation
    cs = read_model_description(str(fmus("neq_cs")))
    assert cs.coSimulation.canHandleVariableCommunicationStepSize and not cs.modelExchange
    assert {v.name: v.start for v in cs.modelVariables}["solver.step"] == "0.0025"
    with zipfile.ZipFile(fmus("neq_cs")) as z:
        assert "binaries/linux64/NewtonEulerQuaternionWithMotorsWithWind.so" in z.namelist()


@pytest.mark.parametrize("key", ["ne_cs", "neq_me", "ne_cvode"])
def test_the_fmu_s_own_values_are_its_start_values(fmus, key):
    md, _, fmu, _ = _instance(fmus(key), "me" if key.endswith("me") else "cs")
    start = [v for v in md.modelVariables if v.start is not None]
    got = fmu.getReal([v.valueReference for v in start])
    assert got == [float(v.start) for v in start]
    fmu.freeInstance()


def _fly(path, kind, sc, **settings):
    """The scenario flown by fmpy.simulate_fmu through the FMU, the PD controller sampled at every
    communication point (held in between); returns the states at t = dt, 2 dt, ..."""
    md, unzipped, fmu, vr = _instance(path, kind)
    names = list(sc.model.STATE_NAMES)
    xs, us = [vr[n] for n in names], [vr[f"w{i}"] for i in range(1, 5)]
    pd = sc.make_input()
    u0 = pd(0.0, sc.x0)
    start = {**{n: float(v) for n, v in zip(names, sc.x0)}, **{f"w{i + 1}": float(u0[i]) for i in range(4)},
             **settings}
    rows = []

    def step_finished(t, recorder):
        x = np.array(fmu.getReal(xs))
        rows.append(x)
        fmu.setReal(us, [float(w) for w in pd(t, x)])
        return True

    simulate_fmu(unzipped, model_description=md, fmu_instance=fmu, start_time=0.0, stop_time=sc.t_final,
                 solver="Euler", step_size=sc.dt, output_interval=sc.dt, start_values=start,
                 step_finished=step_finished)
    fmu.freeInstance()
    return np.array(rows)


@pytest.mark.parametrize("key, kind, method", [("ne_cs", "cs", "rk4"), ("ne_me", "me", "euler")])
def test_fmpy_flies_the_papers_pd_scenario_as_qc_simulate_does(fmus, key, kind, method):
    """Co-simulation RK4 against simulate's rk4, model exchange under fmpy's fixed-step Euler against
    simulate's euler: the same steps of the same law, so the same numbers (1e-9 asked, 0 measured)."""
    sc = scenarios.get("luukkonen-pd")
    ref = qc.simulate(sc.model, sc.x0, sc.make_input(), t_final=sc.t_final, dt=sc.dt, method=method,
                      control="sampled")
    got = _fly(fmus(key), kind, sc)
    assert got.shape == ref.x[1:].shape
    assert np.max(np.abs(got - ref.x[1:])) <= TOL
    assert abs(got[-1, 2]) < 0.1 and np.max(np.abs(got[-1, 6:9])) < 1e-3  # and it hovered (z -> 0, level)


def test_fmpy_flies_the_pd_scenario_on_cvode_as_qc_simulate_does(fmus):
    """The CVODE FMU, at its default tolerances, against simulate's cvode at its own (rtol 1e-6, atol 1e-9):
    the FMU drives CVODE as simulate does (the same settings, CVodeReInit only where the held input
    changes, a stop at each communication point). Each of those decisions shows well above 1e-9 here (another
    first step changes the flight by 3e-6, a step limit of 0.5 ms by 5e-5), so 1e-9 holds only if all
    agree; what is left is rounding, and the two link different SUNDIALS releases (the FMU the system's,
    6.4.1 on Debian 12; the extension the sundials4py wheel's CVODES 7): measured 0."""
    sc = scenarios.get("luukkonen-pd")
    ref = qc.simulate(sc.model, sc.x0, sc.make_input(), t_final=sc.t_final, dt=sc.dt, method="cvode",
                      control="sampled")
    got = _fly(fmus("ne_cvode"), "cs", sc)
    assert np.max(np.abs(got - ref.x[1:])) <= TOL
    rk4 = qc.simulate(sc.model, sc.x0, sc.make_input(), t_final=sc.t_final, dt=sc.dt, control="sampled")
    assert np.max(np.abs(got - rk4.x[1:])) > 1e-4  # CVODE at rtol 1e-6, not RK4, inside (3.5e-4 apart)


def test_co_simulation_sub_steps_end_on_each_communication_point(fmus):
    """solver.step = 2.5 ms inside communication steps of 10 ms: four RK4 sub-steps each, with the
    projection onto |q| = 1 after each, as simulate(dt=2.5 ms) with the PD held for 10 ms (control_dt);
    the papers' PD flight on the quaternion model with motors in a constant wind (the PD sees the
    quaternion's ZYX angles). Then a step of 7 ms, not a multiple: three sub-steps of 7/3 ms ending on it."""
    md, _, fmu, vr = _instance(fmus("neq_cs"), "cs")
    sc = scenarios.get("luukkonen-pd").on_model("newton-euler-quaternion", motors=True)
    model = qc.NewtonEulerQuaternion(sc.model.params, motors=True, wind=qc.wind.Constant(WIND))
    x0, pd = sc.x0, sc.make_input()  # 17 states; scenarios.EulerAngleView(PdController)
    names = list(model.STATE_NAMES)
    xs, us = [vr[n] for n in names], [vr[f"w{i}_cmd"] for i in range(1, 5)]
    ref = qc.simulate(model, x0, pd, t_final=0.5, dt=2.5e-3, control_dt=1e-2)
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.setReal(xs, [float(v) for v in x0])
    fmu.exitInitializationMode()
    t, got = 0.0, []
    for k in range(50):
        x = np.array(fmu.getReal(xs))
        fmu.setReal(us, [float(w) for w in pd(t, x)])
        fmu.doStep(t, (k + 1) * 1e-2 - t)
        t = (k + 1) * 1e-2
        got.append(fmu.getReal(xs))
    assert np.max(np.abs(np.array(got) - ref.x[4::4])) <= TOL
    x = np.array(fmu.getReal(xs))
    u = np.array(fmu.getReal(us))
    fmu.doStep(t, 7e-3)
    want = x
    for j in range(3):
        ta, tb = t + 7e-3 * j / 3, (t + 7e-3 * (j + 1) / 3 if j < 2 else t + 7e-3)
        want = qc.rk4_step(model, want, u, tb - ta, t=ta)
        want[6:10] /= np.linalg.norm(want[6:10])  # simulate's projection (normalize_state)
    assert np.max(np.abs(np.array(fmu.getReal(xs)) - want)) <= 1e-12
    assert fmu.getRealStatus(2) == pytest.approx(t + 7e-3, abs=1e-15)  # fmi2LastSuccessfulTime
    fmu.terminate()
    fmu.freeInstance()


FULL = dict(c_Dx=0.02, c_Dy=0.03, c_Dz=0.05, k_d=1e-5, k_z=2e-5, k_h=1e-4, k_flap=3e-6, Ixy=1e-4, Ixz=-2e-4,
            Iyz=5e-5, wind_x=1.5, wind_y=-0.7, rotor_radius=0.1, ground_stiffness=2000.0, ground_damping=30.0,
            ground_friction=0.6, omega_min=100.0, omega_max=900.0, motor_offset=150.0, motor_gain=700.0)


@pytest.mark.parametrize("key", ["ne_me", "neq_me"])
def test_derivatives_and_imu_are_the_model_s(fmus, key):
    """fmi2GetDerivatives equals model.derivative, and the IMU outputs the sensors' truth, on random
    states and inputs, with every physics switch on (parameters set through fmi2SetReal)."""
    md, _, fmu, vr = _instance(fmus(key), "me")
    quat = key == "neq_me"
    settings = FULL if quat else {k: v for k, v in FULL.items() if not k.startswith("motor_")}
    params = qc.Params(**settings)
    model = (qc.NewtonEulerQuaternion(params, motors=True, wind=qc.wind.Constant(WIND)) if quat
             else qc.NewtonEuler(params))
    names = list(model.STATE_NAMES)
    us = [v.valueReference for v in md.modelVariables if v.causality == "input"]
    imu = [vr[f"imu.{s}_{a}"] for s in ("accel", "gyro") for a in "xyz"]
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.setReal([vr[k] for k in settings], list(settings.values()))
    fmu.exitInitializationMode()
    fmu.enterContinuousTimeMode()
    rng = np.random.default_rng(3)
    for _ in range(40):
        x = rng.uniform(-1.0, 1.0, len(names))
        x[2] = rng.uniform(-0.5, 0.5)  # above and below the ground plane (contact, ground effect)
        if quat:
            x[6:10] /= np.linalg.norm(x[6:10])
            x[13:17] = rng.uniform(100.0, 900.0, 4)
        u = rng.uniform(-0.2, 1.2, 4) if quat else rng.uniform(200.0, 850.0, 4)
        t = float(rng.uniform(0.0, 5.0))
        fmu.setTime(t)
        fmu.setContinuousStates(x.ctypes.data_as(fmpy.fmi2.POINTER(fmpy.fmi2.c_double)), x.size)
        fmu.setReal(us, [float(v) for v in u])
        dx = np.zeros(x.size)
        fmu.getDerivatives(dx.ctypes.data_as(fmpy.fmi2.POINTER(fmpy.fmi2.c_double)), dx.size)
        want = model.derivative(t, x, u) if quat else model.derivative(x, u)
        scale = np.maximum(np.abs(want), 1e-3 * np.max(np.abs(want)))
        assert np.max(np.abs(dx - want) / scale) <= DTOL
        f_B, w_B = _core._imu_truth(model, [t], x[None], u[None])
        assert np.allclose(fmu.getReal(imu), np.concatenate([f_B[0], w_B[0]]), rtol=DTOL, atol=0)
        z = np.zeros(1)
        fmu.getEventIndicators(z.ctypes.data_as(fmpy.fmi2.POINTER(fmpy.fmi2.c_double)), 1)
        assert z[0] == x[2] - params.ground_z
    fmu.terminate()
    fmu.freeInstance()


def test_model_exchange_stops_at_the_ground_contact(fmus):
    """A drop onto a stiff ground under fmpy's CVODE: the event indicator (the height above the ground
    plane) makes it stop where the contact begins, at the time simulate's Event.crossing finds."""
    params = qc.Params(ground_stiffness=2000.0, ground_damping=30.0, ground_z=-0.2)
    x0 = np.zeros(12)
    x0[2] = 0.3
    ref = qc.simulate(qc.NewtonEuler(params), x0, np.zeros(4), t_final=1.0, dt=1e-3, method="cvode", rtol=1e-10,
                      atol=1e-12, events=[qc.Event.crossing("z", -0.2, direction=-1)])
    start = {"ground_stiffness": 2000.0, "ground_damping": 30.0, "ground_z": -0.2, "z": 0.3,
             **{f"w{i}": 0.0 for i in range(1, 5)}}
    res = simulate_fmu(str(fmus("ne_me")), start_time=0.0, stop_time=1.0, solver="CVode", relative_tolerance=1e-10,
                       output_interval=1e-2, start_values=start, output=["z", "vz"])
    t = res["time"]
    events = t[:-1][np.diff(t) == 0]  # fmpy records before and after each event at the same time
    assert len(events) >= 1
    assert events[0] == pytest.approx(ref.events[0].t, abs=1e-6)
    assert res["z"][-1] > -0.2 - 0.05  # the ground held it (penetration of millimetres, not free fall)


def _logged(path):
    """A co-simulation instance whose log messages are collected in the list returned with it."""
    log = []
    md, unzipped, _, vr = _instance(path, "cs")
    fmu = instantiate_fmu(unzipped, md, fmi_type="CoSimulation",
                          logger=lambda *a: log.append(a[-1].decode() if isinstance(a[-1], bytes) else str(a[-1])))
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    return fmu, vr, log


def _fails(fn, *args):
    with pytest.raises(FMICallException) as e:
        fn(*args)
    return e.value.status


def test_bad_values_are_errors_with_a_message_not_crashes(fmus):
    fmu, vr, log = _logged(fmus("ne_cs"))
    assert _fails(fmu.setReal, [vr["m"]], [-1.0]) == 3  # fmi2Error
    assert any("m [kg] = -1 is invalid: it must be finite and > 0" in m for m in log)
    fmu.setReal([vr["Izz"]], [1.0])  # each field valid on its own, the inertia not (triangle inequality)
    assert _fails(fmu.exitInitializationMode) == 3
    assert any("triangle inequality" in m for m in log)
    fmu.setReal([vr["Izz"]], [8.801e-3])
    fmu.setReal([vr["omega_max"]], [math.inf])  # +inf: an unbounded limit, as Params allows
    fmu.exitInitializationMode()
    assert _fails(fmu.setReal, [vr["w1"]], [math.nan]) == 3
    assert _fails(fmu.setReal, [vr["m"]], [1.0]) == 3  # a fixed parameter after initialisation
    fmu.setReal([vr["w1"]], [-5.0])  # finite, but no rotor speed: simulate's check refuses it in the step
    assert _fails(fmu.doStep, 0.0, 1e-3) == 3
    assert any("rotor 1 speed -5 rad/s is outside" in m for m in log)
    fmu.freeInstance()


def test_bad_solver_settings_and_a_failed_cvode_step_are_errors(fmus):
    fmu, vr, log = _logged(fmus("ne_cvode"))
    fmu.setReal([vr["solver.rtol"]], [1e-20])
    assert _fails(fmu.exitInitializationMode) == 3  # simulate's own check of its options
    assert any("rtol = 1e-20 must be finite and in [1e-14, 1)" in m for m in log)
    fmu.setReal([vr["solver.rtol"]], [1e-6])
    fmu.exitInitializationMode()
    fmu.setReal([vr[f"w{i}"] for i in range(1, 5)], [1e200] * 4)  # finite, but w^2 overflows: f is not finite
    assert _fails(fmu.doStep, 0.0, 1e-3) == 3
    assert any("CVODE returned CV_" in m for m in log), log
    assert _fails(fmu.doStep, 0.0, 1e-3) == 3  # failed: no further steps
    fmu.freeInstance()


def test_unsupported_models_and_options_are_clear_errors(tmp_path, capsys, monkeypatch):
    with pytest.raises(ValueError, match="cannot build an FMU of model 'TangPhelps'"):
        qfmu.build("TangPhelps", out=tmp_path / "a.fmu")
    with pytest.raises(ValueError, match="registry has no NewtonEuler with motors with a wind"):
        qfmu.build("NewtonEuler", motors=True, wind=(1, 0, 0), out=tmp_path / "a.fmu")
    with pytest.raises(ValueError, match="model-exchange FMU has no solver"):
        qfmu.build("NewtonEuler", kind="me", solver="cvode", out=tmp_path / "a.fmu")
    assert main(["fmu", "--model", "Hexacopter", "--out", str(tmp_path / "a.fmu")]) == 2
    assert "cannot build an FMU of model 'Hexacopter'; the models are NewtonEuler, NewtonEulerQuaternion" in \
        capsys.readouterr().err
    # No SUNDIALS: --solver cvode says so before compiling; rk4 needs none.
    monkeypatch.setattr(_toolchain, "sundials", lambda real=_toolchain.sundials: real(prefixes=[str(tmp_path)]))
    assert main(["fmu", "--model", "NewtonEuler", "--solver", "cvode", "--out", str(tmp_path / "a.fmu")]) == 2
    assert "--solver cvode needs SUNDIALS >= 6" in capsys.readouterr().err
    assert not (tmp_path / "a.fmu").exists()


def test_the_package_carries_the_engine_s_headers():
    """The wheel installs the headers its extension was built from into the package (the install rule
    in src/bindings/CMakeLists.txt), and the builder compiles those, not a checkout's."""
    shipped = Path(qfmu.__file__).parents[1] / "include"
    assert (shipped / "quadcopter" / "params.hpp").is_file()
    assert _toolchain.engine_include() == shipped or "QUADCOPTER_INCLUDE_DIR" in os.environ
