"""The command line: list, run and demo write real CSVs and PNG figures."""
import subprocess
import sys

import numpy as np


def run_cli(*args, cwd=None):
    return subprocess.run([sys.executable, "-m", "quadcopter", *args], capture_output=True, text=True, cwd=cwd)


def test_list():
    r = run_cli("list")
    assert r.returncode == 0 and "luukkonen-open-loop" in r.stdout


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


def test_demo_writes_outputs_and_claims(tmp_path):
    r = run_cli("demo", "--out", str(tmp_path / "out"))
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "out" / "luukkonen-open-loop.csv").exists()
    assert (tmp_path / "out" / "luukkonen-open-loop.png").exists()
    assert "about 25 deg" in r.stdout and "climb in the first 0.5 s" in r.stdout
