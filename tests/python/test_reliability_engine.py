"""Regression tests of issue 17's engine defects (D1-D4, D6-D8): each reproducer fails (crashes, hangs or is silently
wrong) without its fix. The crash and Ctrl-C cases run in a subprocess."""
import gc
import math
import os
import signal
import subprocess
import sys
import textwrap
import threading
import time
import weakref

import numpy as np
import pytest

import quadcopter as qc

needs_cvode = pytest.mark.skipif(not qc.HAS_CVODE, reason="built without SUNDIALS CVODE")
VARIABLE = ["rk45", pytest.param("cvode", marks=needs_cvode)]


def run_python(code, **kwargs):
    return subprocess.Popen([sys.executable, "-c", textwrap.dedent(code)], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, **kwargs)


# D2: a fixed step longer than t_final is one shortened step, not none.
def test_fixed_step_longer_than_t_final_takes_one_step(model):
    x0 = model.hover_state()
    w = [700.0, 600.0, 600.0, 600.0]
    big = qc.simulate(model, x0, w, t_final=0.05, dt=1e9)
    one = qc.simulate(model, x0, w, t_final=0.05, dt=0.05)
    assert big.steps == 1 and big.t[-1] == 0.05
    np.testing.assert_array_equal(big.x[-1], one.x[-1])
    assert np.linalg.norm(big.x[-1] - x0) > 1e-3
    # The variable-step output grid follows the same rule: samples at 0 and t_final.
    grid = qc.simulate(model, x0, w, t_final=0.05, dt=1e9, method="rk45")
    np.testing.assert_array_equal(grid.t, [0.0, 0.05])


# D3: breakpoints closer than 64 eps are one, and the row applied is the one after the last.
@pytest.mark.parametrize("method", VARIABLE)
def test_merged_breakpoints_apply_the_row_after_the_last(model, method):
    x0 = model.hover_state()
    tight = dict(rtol=1e-10, atol=1e-12)
    sched = qc.Schedule([0.0, 1e-20], [[0.0] * 4, [700.0] * 4])
    a = qc.simulate(model, x0, sched, t_final=0.5, dt=0.01, method=method, **tight)
    b = qc.simulate(model, x0, [700.0] * 4, t_final=0.5, dt=1e-3)  # rk4
    np.testing.assert_allclose(a.x[-1], b.x[-1], atol=1e-6)
    assert np.all(a.u[1:] == 700.0)

    wh = model.hover_input()
    rows = [wh, [700.0] * 4, [600.0] * 4]
    sched = qc.Schedule([0.0, 0.5, np.nextafter(0.5, 1.0)], rows)
    a = qc.simulate(model, x0, sched, t_final=1.0, dt=0.01, method=method, **tight)
    b = qc.simulate(model, x0, qc.Schedule([0.0, 0.5], [rows[0], rows[2]]), t_final=1.0, dt=1e-3)  # lands on 0.5
    np.testing.assert_allclose(a.x[-1], b.x[-1], atol=1e-6)
    np.testing.assert_array_equal(a.u[a.t >= 0.5], 600.0)


# D4: the C++ controllers are final in Python (simulate would ignore an override).
@pytest.mark.parametrize("name", ["PdController", "FeedforwardController", "IntegratedPdController",
                                  "CheckpointController", "LqrController"])
def test_cpp_controllers_cannot_be_subclassed(name):
    with pytest.raises(TypeError):
        type("Sub", (getattr(qc, name),), {"compute": lambda self, t, x: np.zeros(4)})


def test_controller_base_stays_subclassable(model):
    class Zero(qc.Controller):
        def compute(self, t, x):
            return np.zeros(4)

    traj = qc.simulate(model, model.hover_state(), Zero(), t_final=0.1, dt=1e-2)
    assert np.all(traj.u == 0.0) and traj.x[-1, 2] < model.hover_state()[2]


# D7: a controller with memory runs in one simulate at a time; one per thread equals serial runs.
def checkpoint_controller():
    return qc.CheckpointController(qc.Params(), [[1.0, 0.0, 1.0], [1.0, 1.0, 1.0]])


def fly(model, ctrl):
    return qc.simulate(model, np.zeros(12), ctrl, t_final=3.0, dt=1e-3).x[-1]


def test_stateful_controller_refuses_a_second_concurrent_run(model):
    ctrl = checkpoint_controller()
    seen = []

    def nested(t, x):  # runs inside the outer run, which holds ctrl
        if not seen:
            with pytest.raises(RuntimeError, match="already running"):
                fly(model, ctrl)
            seen.append(t)
        return 1.0

    qc.simulate(model, np.zeros(12), ctrl, t_final=0.05, dt=1e-3, method="rk45", control_dt=1e-3,
                events=[nested])
    assert seen
    ctrl.reset()
    np.testing.assert_array_equal(fly(model, ctrl), fly(model, checkpoint_controller()))  # released


def test_stateful_controllers_one_per_thread_equal_serial_runs(model):
    serial = fly(model, checkpoint_controller())
    results, errors = [None] * 8, []
    barrier = threading.Barrier(8)

    def work(i):
        try:
            ctrl = checkpoint_controller()
            barrier.wait()
            results[i] = fly(model, ctrl)
        except Exception as e:  # noqa: BLE001 -- reported below
            errors.append(e)

    threads = [threading.Thread(target=work, args=(i,)) for i in range(8)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert not errors
    for r in results:
        np.testing.assert_array_equal(r, serial)


# D1: a rollout whose threads cannot all start (address space capped) completes correctly.
@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="RLIMIT_AS and /proc/self/status")
@pytest.mark.parametrize("margin_mib", [300, 24])
def test_rollout_survives_threads_that_cannot_start(margin_mib):
    p = run_python(f"""
        import resource
        import numpy as np
        import quadcopter as qc
        model = qc.NewtonEuler(qc.Params())
        wh = np.tile(model.hover_input(), (1024, 1))
        x0 = np.zeros((1024, 12))
        ref = qc.rollout(x0, wh, 1e-3, 10, threads=1).final
        vm = [int(l.split()[1]) for l in open("/proc/self/status") if l.startswith("VmSize")][0] * 1024
        resource.setrlimit(resource.RLIMIT_AS, (vm + {margin_mib} * 2**20, resource.RLIM_INFINITY))
        r = qc.rollout(x0, wh, 1e-3, 10, threads=256)
        assert np.array_equal(r.final, ref), "results differ"
        print("threads", r.threads)
        big = qc.rollout(x0, wh, 1e-3, 1, threads=20000)
        print("capped", big.threads)
    """)
    out, err = p.communicate(timeout=120)
    assert p.returncode == 0, err
    lines = dict(line.split() for line in out.split("\n") if line)
    assert 1 <= int(lines["threads"]) <= 256
    assert int(lines["capped"]) <= 4 * (os.cpu_count() or 1)


# D6: Ctrl-C ends a run whose input is never sampled again, promptly, with KeyboardInterrupt.
@pytest.mark.skipif(sys.platform.startswith("win"), reason="SIGINT to a subprocess")
@pytest.mark.parametrize("method", ["rk4", "rk45", pytest.param("cvode", marks=needs_cvode)])
def test_ctrl_c_interrupts_a_rarely_sampled_run(method):
    # A child inherits SIG_IGN from a shell that ignores SIGINT (nohup, a background job), and Python
    # then installs no handler: the child sets the interpreter's own, as a foreground process has it.
    p = run_python(f"""
        import math, signal, sys
        signal.signal(signal.SIGINT, signal.default_int_handler)
        import quadcopter as qc
        model = qc.NewtonEuler(qc.Params())
        print("ready", flush=True)
        qc.simulate(model, model.hover_state(), model.hover_input(), t_final=1e4, dt=1e-4, method="{method}",
                    control_dt=math.inf, record_every=10**6,
                    **({{}} if "{method}" == "rk4" else dict(max_step=1e-6, max_steps=10**12)))
        print("finished", flush=True)
    """)
    assert p.stdout.readline().strip() == "ready"
    time.sleep(1.0)
    sent = time.monotonic()
    p.send_signal(signal.SIGINT)
    try:
        out, err = p.communicate(timeout=10)
    except subprocess.TimeoutExpired:
        p.kill()
        p.communicate()
        pytest.fail("simulate ignored Ctrl-C for 10 s")
    assert time.monotonic() - sent < 5.0
    assert "KeyboardInterrupt" in err and "finished" not in out
    assert p.returncode != 0



# D8: an Event whose callable refers back to its owner is collected with it.
def test_event_referring_to_its_owner_is_garbage_collected(model):
    class Owner:
        def __init__(self):
            self.event = qc.Event(self.g, name="ground", direction=-1)
            self.payload = bytearray(10**6)

        def g(self, t, x):
            return x[2] + 0.5  # 0.5 m below the start

    kept = Owner()
    refs = [weakref.ref(Owner()) for _ in range(20)]
    gc.collect()
    assert all(r() is None for r in refs)
    # A live one still works after a collection.
    traj = qc.simulate(model, np.zeros(12), np.zeros(4), t_final=2.0, dt=0.01, method="rk45",
                       events=[kept.event])
    assert traj.status == "event" and traj.events[0].name == "ground"
