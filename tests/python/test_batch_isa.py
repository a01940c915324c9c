"""The batched kernels' x86-64 levels (runtime dispatch): reporting and choosing the level, results at
every level against the baseline level, thread-count independence per level, the vectorised sincos
bound per level, QUADCOPTER_BATCH_ISA, and the proof that the baseline path runs no wider
instruction: a run under qemu-user with a CPU model without AVX, the disassembly of the module and
the symbols the per-level kernel objects export (the ODR isolation, src/bindings/batch/batch_kernels.hpp).
"""
import glob
import os
import shutil
import subprocess
import sys
import textwrap

import numpy as np
import pytest

import quadcopter as qc
from quadcopter import _core

LEVELS = tuple(qc.batch_isa_levels())
WIDE = tuple(level for level in LEVELS if level != "baseline")
PKG = os.path.dirname(qc.__file__)
CORE_SO = _core.__file__
QEMU = shutil.which("qemu-x86_64")
NO_AVX_CPU = "Westmere"  # qemu model: SSE4.2, no AVX
AVX2_CPU = "Haswell"


def scenario(n, dtype, seed=3):
    rng = np.random.default_rng(seed)
    x0 = (0.3 * rng.uniform(-1, 1, (n, 12))).astype(dtype)
    masses = qc.Params().m * (1 + 0.2 * rng.uniform(-1, 1, n))
    omega = (qc.hover_speed(qc.Params()) * (1 + 0.01 * rng.uniform(-1, 1, (n, 4)))).astype(dtype)
    return x0, omega, {"m": masses}


@pytest.fixture
def level_restored():
    previous = qc.batch_isa()
    yield
    qc.set_batch_isa(previous)


def run_at(level, dtype, threads=None, controller=None, n=45, steps=300):
    qc.set_batch_isa(level)
    x0, omega, params = scenario(n, dtype)
    if controller is not None:
        omega = None
    return qc.rollout(x0, omega, 1e-3, steps, params=params, threads=threads, controller=controller).final


def test_the_level_is_reported_and_the_best_one_is_the_default():
    assert "baseline" in LEVELS
    assert list(LEVELS) == [lv for lv in ("baseline", "avx2", "avx512") if lv in LEVELS]
    assert qc.batch_isa() in LEVELS
    if not os.environ.get("QUADCOPTER_BATCH_ISA"):
        assert qc.BATCH_ISA == LEVELS[-1]
    wide = {"baseline": 16, "avx2": 32, "avx512": 64}[qc.batch_isa()]
    assert qc.batch_lanes(np.float64) == wide // 8  # one register per lane vector
    assert qc.batch_lanes("float32") == wide // 4


def test_set_batch_isa_checks_the_level(level_restored):
    assert qc.set_batch_isa("baseline") in LEVELS
    assert qc.batch_isa() == "baseline"
    assert qc.batch_lanes(np.float64) == 2
    with pytest.raises(ValueError, match="'baseline', 'avx2' or 'avx512'"):
        qc.set_batch_isa("sse9")
    for level in ("avx2", "avx512"):
        if level not in LEVELS:
            with pytest.raises(ValueError, match=f"'{level}' is not available: "):
                qc.set_batch_isa(level)
    with pytest.raises(ValueError, match="float32 or float64"):
        qc.batch_lanes(np.int32)


@pytest.mark.parametrize("dtype", [np.float64, np.float32])
@pytest.mark.parametrize("level", WIDE or ["(no wide level on this CPU)"])
def test_each_level_equals_the_baseline_bit_for_bit(level, dtype, level_restored):
    """The wide kernels run the baseline's operations (no FMA contraction: -ffp-contract=off), so every
    level gives the same bits: open loop, in-loop PD and LQR, and a batch small enough for W = 1."""
    if level not in LEVELS:
        pytest.skip(f"this CPU runs no level wider than baseline: {LEVELS}")
    K = np.asarray(qc.design_hover_lqr(qc.NewtonEuler(qc.Params()), np.eye(12), np.eye(4))[0].K)
    for controller, n in ((None, 45), ("pd", 45), (K, 45), (None, 1), ("pd", 3)):
        base = run_at("baseline", dtype, controller=controller, n=n)
        wide = run_at(level, dtype, controller=controller, n=n)
        assert wide.dtype == dtype
        assert np.array_equal(wide, base)
    x = np.linspace(-1e4, 1e4, 100003).astype(dtype)  # the vectorised sincos alone, far beyond flight angles
    qc.set_batch_isa("baseline")
    base = _core._batch_sincos(x)
    qc.set_batch_isa(level)
    wide = _core._batch_sincos(x)
    assert np.array_equal(wide[0], base[0]) and np.array_equal(wide[1], base[1])


@pytest.mark.parametrize("level", LEVELS)
def test_each_level_is_bit_identical_for_any_thread_count(level, level_restored):
    for dtype in (np.float64, np.float32):
        ref = run_at(level, dtype, threads=1, n=77)
        for threads in (2, 3, 5):
            assert np.array_equal(run_at(level, dtype, threads=threads, n=77), ref)


@pytest.mark.parametrize("level", LEVELS)
def test_vectorised_sincos_error_bound_at_each_level(level, level_restored):
    """At most 1 ULP (double) for |x| <= 1e5 and 2 / 3 ULP (float) for |x| <= 2 pi / 1e4, as in C++."""
    if np.finfo(np.longdouble).nmant < 63:
        pytest.skip("np.longdouble is not x87 extended precision here: no reference for double")
    qc.set_batch_isa(level)
    rng = np.random.default_rng(11)
    for dtype, lim, bound in ((np.float64, 2 * np.pi, 1.0), (np.float64, 1e5, 1.0),
                              (np.float32, 2 * np.pi, 2.0), (np.float32, 1e4, 3.0)):
        x = np.concatenate([np.linspace(-lim, lim, 1 << 16), rng.uniform(-lim, lim, 1 << 16)]).astype(dtype)
        s, c = _core._batch_sincos(x)
        assert s.dtype == dtype and c.dtype == dtype
        xl = x.astype(np.longdouble)
        for got, ref in ((s, np.sin(xl)), (c, np.cos(xl))):
            ref_t = ref.astype(dtype)
            ulp = np.spacing(np.abs(ref_t)).astype(np.longdouble)
            err = np.abs(got.astype(np.longdouble) - ref) / ulp
            assert float(err.max()) <= bound, (level, dtype, lim)
    s, c = _core._batch_sincos(np.array([np.nan, np.inf, -0.0]))
    assert np.isnan(s[:2]).all() and np.isnan(c[:2]).all()
    assert s[2] == 0 and np.signbit(s[2]) and c[2] == 1


def run_python(code, env=None, prefix=(), timeout=600):
    full_env = dict(os.environ)
    full_env.pop("QUADCOPTER_BATCH_ISA", None)
    full_env.update(env or {})
    return subprocess.run([*prefix, sys.executable, "-c", textwrap.dedent(code)], env=full_env, capture_output=True,
                          text=True, timeout=timeout)


def test_the_environment_variable_lowers_the_level():
    code = "import quadcopter as qc; print(qc.BATCH_ISA, qc.batch_isa())"
    out = run_python(code, {"QUADCOPTER_BATCH_ISA": "baseline"})
    assert out.returncode == 0, out.stderr
    assert out.stdout.split() == ["baseline", "baseline"]
    # Wider than the CPU runs: the best it runs, with a warning; unknown: ignored, with a warning.
    out = run_python("import warnings; warnings.simplefilter('always'); " + code, {"QUADCOPTER_BATCH_ISA": "avx512"})
    assert out.returncode == 0, out.stderr
    if "avx512" in LEVELS:
        assert out.stdout.split() == ["avx512", "avx512"]
    else:
        assert out.stdout.split()[0] == LEVELS[-1]
        assert "this machine runs at most" in out.stderr
    out = run_python(code, {"QUADCOPTER_BATCH_ISA": "sse9"})
    assert out.returncode == 0, out.stderr
    assert out.stdout.split()[0] == LEVELS[-1]
    assert "'sse9' is not one of baseline, avx2, avx512: ignored" in out.stderr



@pytest.mark.skipif(not WIDE, reason="this CPU runs no wide level (or the build has none)")
def test_a_build_without_a_level_s_kernels_runs_the_next_lower_and_says_why(tmp_path):
    """A source build with QUADCOPTER_KERNEL_LEVELS=host has only its CPU's levels: a copy of the package
    without the widest level's object imports, dispatches to the next lower level and names the reason."""
    widest = WIDE[-1]
    pkg = tmp_path / "quadcopter"
    shutil.copytree(PKG, pkg, ignore=shutil.ignore_patterns(f"_batch_{widest}.so", "__pycache__"))
    code = f"""
        import quadcopter as qc
        print(qc.batch_isa(), ",".join(qc.batch_isa_levels()))
        try:
            qc.set_batch_isa("{widest}")
        except ValueError as e:
            print(e)
        """
    out = run_python(code, {"PYTHONPATH": str(tmp_path)})
    assert out.returncode == 0, out.stderr
    first, reason = out.stdout.splitlines()[:2]
    lower = LEVELS[LEVELS.index(widest) - 1]
    assert first.split() == [lower, ",".join(LEVELS[:LEVELS.index(widest)])]
    assert f"this build has no {widest} kernels" in reason and "QUADCOPTER_KERNEL_LEVELS=host" in reason

QEMU_ROLLOUT = """
import sys
import numpy as np
import quadcopter as qc
x0 = np.load(sys.argv[1] if len(sys.argv) > 1 else "{x0}")
r64 = qc.rollout(x0, None, 1e-3, 50, controller="pd", threads=2).final
r32 = qc.rollout(x0.astype(np.float32), None, 1e-3, 50, controller="pd", threads=2).final
np.save("{out64}", r64)
np.save("{out32}", r32)
print(qc.batch_isa(), qc.batch_isa_levels())
"""


def numpy_imports_under(cpu):
    """None if `import numpy` runs under qemu's `cpu` model in the inherited environment, else why not.
    Some machines set OPENBLAS_CORETYPE (Haswell, say) for OpenBLAS's sake; tests must not change it,
    and it makes NumPy's own OpenBLAS run that core's kernels whatever CPU qemu emulates, so NumPy's
    import alone dies with SIGILL on an older model. That says nothing of this package's code."""
    out = run_python("import numpy", prefix=(QEMU, "-cpu", cpu))
    if out.returncode == 0:
        return None
    core = os.environ.get("OPENBLAS_CORETYPE")
    forced = f"OPENBLAS_CORETYPE={core} is set, so " if core else ""
    return (f"{forced}`import numpy` alone fails under qemu-x86_64 -cpu {cpu} (exit {out.returncode}: "
            f"{out.stderr.strip()[-200:]}); this package's code is not reached")


def rollout_under_qemu(tmp_path, cpu, asked):
    """The rollout of QEMU_ROLLOUT under qemu's `cpu` model with QUADCOPTER_BATCH_ISA=`asked`: the
    level it ran at and the levels it reported; the results must equal the native baseline's bits."""
    reason = numpy_imports_under(cpu)
    if reason is not None:
        pytest.skip(reason)
    x0, _, _ = scenario(21, np.float64)
    np.save(tmp_path / "x0.npy", x0)
    code = QEMU_ROLLOUT.format(x0=tmp_path / "x0.npy", out64=tmp_path / "q64.npy", out32=tmp_path / "q32.npy")
    out = run_python(code, {"QUADCOPTER_BATCH_ISA": asked}, prefix=(QEMU, "-cpu", cpu))
    assert out.returncode == 0, out.stderr[-3000:]
    qc.set_batch_isa("baseline")
    assert np.array_equal(np.load(tmp_path / "q64.npy"), qc.rollout(x0, None, 1e-3, 50, controller="pd").final)
    assert np.array_equal(np.load(tmp_path / "q32.npy"),
                          qc.rollout(x0.astype(np.float32), None, 1e-3, 50, controller="pd").final)
    level, levels = out.stdout.split(maxsplit=1)
    return level, levels.strip()


@pytest.mark.skipif(QEMU is None, reason="qemu-user is not installed (tools/install-system-deps.sh installs it)")
def test_the_baseline_level_runs_on_a_cpu_without_avx(tmp_path, level_restored):
    """Import and a rollout under qemu-x86_64 -cpu Westmere (no AVX): the dispatch picks the baseline
    even when asked for AVX2, nothing executes an AVX instruction (qemu would kill the process with
    SIGILL, as the control below shows), and the results equal the native baseline level's bit for bit.
    Skipped, with the reason, where the inherited environment forces NumPy onto wider code (then the
    test below still proves the dispatch on a CPU model without AVX-512)."""
    level, levels = rollout_under_qemu(tmp_path, NO_AVX_CPU, "avx2")
    assert level == "baseline"
    assert levels == "['baseline']"


@pytest.mark.skipif(QEMU is None, reason="qemu-user is not installed (tools/install-system-deps.sh installs it)")
@pytest.mark.skipif(not os.path.exists(os.path.join(PKG, "_batch_avx2.so")), reason="no AVX2 kernels in this build")
def test_the_avx2_level_runs_on_a_cpu_without_avx512(tmp_path, level_restored):
    """Under qemu-x86_64 -cpu Haswell (AVX2, FMA, no AVX-512) the dispatch reports the levels up to AVX2,
    refuses AVX-512 when asked for it (so its kernels never execute: qemu would end the process with
    SIGILL) and the AVX2 kernels give the native baseline's bits. It holds on machines whose
    OPENBLAS_CORETYPE forces Haswell kernels, where the Westmere test above cannot run."""
    level, levels = rollout_under_qemu(tmp_path, AVX2_CPU, "avx512")
    assert level == "avx2"
    assert levels == "['baseline', 'avx2']"


PROBE = """
import ctypes, sys
lib = ctypes.CDLL(sys.argv[1])
probe = getattr(lib, "quadcopter_batch_kernels_" + sys.argv[2] + "_probe")
probe.restype = ctypes.c_double
probe.argtypes = [ctypes.c_double]
print(probe(0.5))
"""


@pytest.mark.skipif(QEMU is None, reason="qemu-user is not installed (tools/install-system-deps.sh installs it)")
@pytest.mark.skipif(not os.path.exists(os.path.join(PKG, "_batch_avx2.so")), reason="no AVX2 kernels in this build")
def test_control_qemu_kills_avx2_code_on_the_cpu_without_avx():
    """The control of the test above: the AVX2 kernels' probe (lane arithmetic at that level) dies with
    SIGILL under the CPU model without AVX and runs under a Haswell model."""
    so = os.path.join(PKG, "_batch_avx2.so")
    bad = subprocess.run([QEMU, "-cpu", NO_AVX_CPU, sys.executable, "-c", PROBE, so, "avx2"], capture_output=True,
                         text=True, timeout=300)
    assert bad.returncode == -4, (bad.returncode, bad.stderr[-2000:])  # SIGILL
    good = subprocess.run([QEMU, "-cpu", AVX2_CPU, sys.executable, "-c", PROBE, so, "avx2"], capture_output=True,
                          text=True, timeout=300)
    assert good.returncode == 0, good.stderr[-2000:]
    lanes = 32 // 8  # one AVX2 register of doubles
    assert float(good.stdout) == pytest.approx(np.sin(2 * (0.5 + np.arange(lanes))).sum(), rel=1e-14, abs=1e-14)


def tool(name):
    path = shutil.which(name)
    if path is None:
        pytest.skip(f"{name} (binutils) is not installed")
    return path


def disassembly(path):
    return subprocess.run([tool("objdump"), "-d", "--no-show-raw-insn", path], capture_output=True, text=True,
                          check=True).stdout


def test_the_module_itself_has_no_avx_instruction():
    """_core (the baseline kernels included) is baseline x86-64: no instruction names a ymm or zmm
    register and none is VEX/EVEX-encoded (AVX mnemonics start with v: vmovapd, vfmadd..., vzeroupper)."""
    text = disassembly(CORE_SO)
    insns = [line.split("\t", 1)[1] for line in text.splitlines() if line.startswith(" ") and "\t" in line]
    assert len(insns) > 10000
    wide = [i for i in insns if "%ymm" in i or "%zmm" in i or i.lstrip().startswith("v")]
    assert wide == [], wide[:10]


@pytest.mark.parametrize("level,register", [("avx2", "%ymm"), ("avx512", "%zmm")])
def test_each_wide_kernel_object_uses_its_registers_and_exports_only_its_table(level, register):
    so = os.path.join(PKG, f"_batch_{level}.so")
    if not os.path.exists(so):
        pytest.skip(f"no {level} kernels in this build (not x86-64 GCC/Clang)")
    assert register in disassembly(so)
    dynamic = subprocess.run([tool("nm"), "-D", "--defined-only", so], capture_output=True, text=True,
                             check=True).stdout.split("\n")
    exported = sorted(line.split()[-1] for line in dynamic if line.strip())
    assert exported == [f"quadcopter_batch_kernels_{level}", f"quadcopter_batch_kernels_{level}_probe"]


@pytest.mark.parametrize("level", ["avx2", "avx512"])
def test_every_other_symbol_of_a_wide_kernel_object_is_local(level):
    """The full symbol table of _batch_<level>.so: its inline functions (Eigen's, the standard library's,
    the lanes' in quadcopter::batch::isa_<level>) are all local (lower-case nm types), so neither the
    static nor the dynamic linker can bind another object's reference to them."""
    # The installed copy is stripped (pip install strips); the build tree of `make python` keeps its table.
    repo = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    candidates = [os.path.join(PKG, f"_batch_{level}.so"),
                  *sorted(glob.glob(os.path.join(repo, "build", "python-*", "src", "bindings", f"_batch_{level}.so")))]
    lines = []
    for so in filter(os.path.exists, candidates):
        lines = subprocess.run([tool("nm"), "-C", "--defined-only", so], capture_output=True,
                               text=True).stdout.splitlines()
        if lines:
            break
    if not lines:
        pytest.skip(f"no unstripped {level} kernel object (looked at {candidates})")
    assert any(f"quadcopter::batch::isa_{level}::" in line for line in lines)
    non_local = sorted(line.split(" ", 2)[2] for line in lines if line.split(" ")[1].isupper())
    assert non_local == [f"quadcopter_batch_kernels_{level}", f"quadcopter_batch_kernels_{level}_probe"]
