"""The command line: list, run and demo write real CSVs and PNG figures."""
import subprocess
import sys

import numpy as np
import pytest


def run_cli(*args, cwd=None):
    return subprocess.run([sys.executable, "-m", "quadcopter", *args], capture_output=True, text=True, cwd=cwd)


PAPER_SCENARIOS = ("luukkonen-open-loop", "luukkonen-pd", "luukkonen-feedforward", "luukkonen-integrated-pd",
                   "luukkonen-checkpoints", "tang-phelps-uncontrolled", "tang-phelps-lqr")
SE3_SCENARIOS = ("se3-flip", "se3-figure-eight")  # the quaternion model: 13 states
SCENARIOS = PAPER_SCENARIOS + SE3_SCENARIOS
HEADER = "t,x,y,z,vx,vy,vz,phi,theta,psi,p,q,r,w1,w2,w3,w4"
QUATERNION_HEADER = "t,x,y,z,vx,vy,vz,qw,qx,qy,qz,p,q,r,w1,w2,w3,w4"


def header(name):
    return QUATERNION_HEADER if name in SE3_SCENARIOS else HEADER


def test_list():
    r = run_cli("list")
    assert r.returncode == 0
    assert [line.split()[0] for line in r.stdout.splitlines()] == list(SCENARIOS)


def test_run_every_scenario_with_options(tmp_path):
    for name in SCENARIOS:
        csv = tmp_path / f"{name}.csv"
        r = run_cli("run", name, "--t-final", "0.5", "--csv", str(csv))
        assert r.returncode == 0, r.stderr
        assert csv.read_text().splitlines()[0] == header(name)
        data = np.loadtxt(csv, delimiter=",", skiprows=1)
        n = len(header(name).split(","))
        assert data.shape[1] == n and data[-1, 0] == 0.5 and np.all(data[:, n - 4:] >= 0)
    r = run_cli("run", "luukkonen-pd", "--method", "rk45", "--rtol", "1e-8", "--atol", "1e-10", "--dt", "0.01",
                "--t-final", "1", "--csv", str(tmp_path / "v.csv"))
    assert r.returncode == 0, r.stderr
    assert np.loadtxt(tmp_path / "v.csv", delimiter=",", skiprows=1).shape == (101, 17)
    r = run_cli("run", "luukkonen-pd", "--control", "sampled", "--t-final", "0.1")
    assert r.returncode == 0, r.stderr
    # A continuous scenario stays continuous with an adaptive method; sampling it is explicit.
    r = run_cli("run", "luukkonen-pd", "--method", "rk45", "--t-final", "1")
    assert r.returncode == 0 and "0 restarts (continuous control)" in r.stdout, r.stdout + r.stderr
    r = run_cli("run", "luukkonen-pd", "--method", "rk45", "--t-final", "1", "--control-dt", "0.01")
    assert r.returncode == 0 and "99 restarts (sampled control)" in r.stdout, r.stdout + r.stderr
    r = run_cli("run", "luukkonen-pd", "--method", "rk45", "--control", "continuous", "--control-dt", "0.01")
    assert r.returncode == 2 and "no control_dt" in r.stderr
    r = run_cli("run", "luukkonen-pd", "--control", "always")
    assert r.returncode == 2 and "invalid choice" in r.stderr and "continuous" in r.stderr


def test_run_writes_csv_and_png(tmp_path):
    csv, png = tmp_path / "a.csv", tmp_path / "a.png"
    r = run_cli("run", "luukkonen-open-loop", "--dt", "1e-3", "--csv", str(csv), "--plot", str(png))
    assert r.returncode == 0, r.stderr
    data = np.loadtxt(csv, delimiter=",", skiprows=1)
    assert data.shape == (2001, 17)
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 20000


def test_unknown_names_give_clear_errors():
    r = run_cli("run", "nope")
    assert r.returncode == 2 and "valid scenarios: luukkonen-open-loop" in r.stderr
    r = run_cli("run", "luukkonen-open-loop", "--method", "rk9")
    assert r.returncode == 2 and "invalid choice" in r.stderr
    r = run_cli("run", "luukkonen-open-loop", "--dt", "-1")
    assert r.returncode == 2 and "dt" in r.stderr
    # R12 (issue 32): --control-dt 0 ran continuous control although the option "implies sampled"
    r = run_cli("run", "luukkonen-pd", "--control-dt", "0")
    assert r.returncode == 2 and "argument --control-dt: must be a finite number > 0, got 0" in r.stderr
    # ... and a negative episode seed was a Gymnasium traceback with exit status 1
    pytest.importorskip("gymnasium")
    r = run_cli("env", "quadcopter/Hover-v0", "--out", "never.gif", "--seed", "-1")
    assert r.returncode == 2 and "error: seed must be an integer >= 0 or None, got -1" in r.stderr


def test_demo_writes_outputs_and_claims(tmp_path):
    r = run_cli("demo", "--out", str(tmp_path / "out"))
    assert r.returncode == 0, r.stderr
    for name in SCENARIOS:
        assert (tmp_path / "out" / f"{name}.csv").read_text().startswith(header(name) + "\n")
        assert (tmp_path / "out" / f"{name}.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
        assert name in r.stdout
    assert "about 25 deg" in r.stdout and "climb in the first 0.5 s" in r.stdout
    assert "over 1 m, +x" in r.stdout and "reaches the final destination" in r.stdout
    assert "erratum TP10" in r.stdout
    # The SE(3) rows: this project's own claims, each holding; the paper rows name their paper.
    se3_rows = [line for line in r.stdout.splitlines() if line.startswith("se3-") and ": wrote" not in line]
    assert len(se3_rows) == 11 and all("own (SE(3): Lee et al. 2010)" in line for line in se3_rows)
    assert all(line.rstrip().endswith(("yes", "-")) for line in se3_rows), se3_rows
    assert "rolls a full turn about x_B" in r.stdout and "RMS position error after 4 s" in r.stdout
    assert any(line.startswith("luukkonen-pd") and "Luukkonen 2011" in line for line in r.stdout.splitlines())
    # Software in the loop (issue 14): flown on the estimated state through turbulence, every claim holding.
    assert (tmp_path / "out" / "sil-turbulence.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert (tmp_path / "out" / "sil-turbulence.csv").read_text().startswith("t,")
    sil_rows = [line for line in r.stdout.splitlines() if line.startswith("sil-turbulence") and ": wrote" not in line]
    assert len(sil_rows) == 5 and all(line.rstrip().endswith("yes") for line in sil_rows), sil_rows


def test_run_on_another_model(tmp_path):
    # A NewtonEuler scenario on the quaternion model: the initial state converted, 13 states out.
    csv = tmp_path / "q.csv"
    r = run_cli("run", "luukkonen-open-loop", "--model", "newton-euler-quaternion", "--csv", str(csv))
    assert r.returncode == 0, r.stderr
    assert csv.read_text().splitlines()[0] == QUATERNION_HEADER
    q = np.loadtxt(csv, delimiter=",", skiprows=1)
    assert run_cli("run", "luukkonen-open-loop", "--csv", str(tmp_path / "e.csv")).returncode == 0
    e = np.loadtxt(tmp_path / "e.csv", delimiter=",", skiprows=1)
    assert q.shape == (e.shape[0], 18)
    np.testing.assert_allclose(q[:, 1:7], e[:, 1:7], atol=1e-9)  # the same motion (away from the singularity)
    # The quaternion scenario on the Euler model (a roll flip keeps theta near 0) and with motors.
    r = run_cli("run", "se3-figure-eight", "--model", "newton-euler", "--t-final", "1", "--csv", str(csv))
    assert r.returncode == 0, r.stderr
    assert csv.read_text().splitlines()[0] == HEADER
    r = run_cli("run", "se3-figure-eight", "--motors", "--t-final", "1", "--csv", str(csv), "--plot",
                str(tmp_path / "m.png"))
    assert r.returncode == 0, r.stderr
    assert csv.read_text().splitlines()[0] == QUATERNION_HEADER.replace(",w1,w2,w3,w4", ",w1,w2,w3,w4,w1_cmd,w2_cmd,w3_cmd,w4_cmd")
    assert (tmp_path / "m.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    # An Euler-angle controller on the quaternion model sees the ZYX angles of the quaternion.
    r = run_cli("run", "luukkonen-pd", "--model", "newton-euler-quaternion", "--t-final", "1", "--csv", str(csv))
    assert r.returncode == 0, r.stderr


def test_variable_step_flip_stops_at_its_start(tmp_path):
    # From an exact hover CVODE's steps grow over the equilibrium; the flip's start and end are the
    # controller's stop_times(), so the solver stops there and cannot step over it (before they
    # existed it took 6 steps over 5 s and never flipped unless --max-step bounded the step).
    csv = tmp_path / "f.csv"
    finals = []
    for extra in ((), ("--max-step", "0.01")):
        r = run_cli("run", "se3-flip", "--method", "cvode", "--dt", "0.01", *extra, "--csv", str(csv))
        assert r.returncode == 0, r.stderr
        x = np.loadtxt(csv, delimiter=",", skiprows=1)
        assert x[:, 3].min() < 1.9  # z: the flip loses altitude
        finals.append(x[-1, 1:4])
    assert np.abs(finals[0] - finals[1]).max() < 1e-2  # back at the hover point either way


def test_unsupported_model_combinations_exit_2():
    for args in (("luukkonen-checkpoints", "--model", "newton-euler-quaternion"),
                 ("tang-phelps-lqr", "--motors"), ("tang-phelps-uncontrolled", "--model", "newton-euler")):
        r = run_cli("run", *args)
        assert r.returncode == 2, (args, r.stderr)
        assert r.stderr.count("\n") == 1 and r.stderr.startswith("error: scenario"), r.stderr
        assert "NewtonEuler or NewtonEulerQuaternion" in r.stderr
    r = run_cli("run", "se3-flip", "--model", "euler-lagrange")
    assert r.returncode == 2 and "invalid choice" in r.stderr and "newton-euler-quaternion" in r.stderr


# Before any scenario is built: a run that started would fail this check with a traceback.
_NO_RUN = ("import sys; import quadcopter.__main__ as cli; "
           "cli.scenarios.get = lambda name: sys.exit('error: the simulation ran before the output check'); "
           "sys.exit(cli.main(sys.argv[1:]))")


def run_cli_without_simulating(*args):
    return subprocess.run([sys.executable, "-c", _NO_RUN, *args], capture_output=True, text=True, timeout=120)


@pytest.mark.parametrize("option, path, match", [
    ("--csv", "/nonexistent/x.csv", "the directory /nonexistent does not exist"),
    ("--csv", "{tmp}", "is a directory"),
    ("--csv", "/dev/full", "cannot be written"),
    ("--plot", "/nonexistent/x.png", "the directory /nonexistent does not exist"),
    ("--plot", "{tmp}", "is a directory"),
])
def test_unwritable_outputs_are_refused_before_the_run(tmp_path, option, path, match):
    path = path.format(tmp=tmp_path)
    for run in (run_cli_without_simulating, run_cli):
        r = run("run", "luukkonen-open-loop", option, path)
        assert r.returncode == 2, r.stderr
        assert r.stderr.startswith(f"error: {option} {path}: ") and match in r.stderr
        assert "Traceback" not in r.stderr and r.stdout == ""


def test_unwritable_demo_folder_is_refused_before_the_runs(tmp_path):
    (tmp_path / "file").write_text("")
    for out, match in (("/dev/null", "exists and is not a directory"),
                       (str(tmp_path / "file" / "sub"), "cannot create the directory")):
        for run in (run_cli_without_simulating, run_cli):
            r = run("demo", "--out", out)
            assert r.returncode == 2, r.stderr
            assert r.stderr.startswith(f"error: --out {out}: ") and match in r.stderr
            assert "Traceback" not in r.stderr and r.stdout == ""


def test_writable_device_is_accepted(tmp_path):
    r = run_cli("run", "luukkonen-open-loop", "--t-final", "0.1", "--csv", "/dev/null")
    assert r.returncode == 0, r.stderr
