"""The installed wheel runs what a user needs without a build (tools/check-wheel.sh runs it in a
fresh venv): CVODE in the continuous closed loop, a rollout at every batch level this CPU runs (the
same bits as the baseline's), an env step; and its extension objects need no shared library
outside the wheel but the manylinux set (libc, libm, libstdc++, libgcc_s, the loader)."""
import os
import subprocess
import sys

import numpy as np

import quadcopter as qc

ALLOWED = ("linux-vdso.so", "libc.so", "libm.so", "libstdc++.so", "libgcc_s.so", "libpthread.so", "libdl.so",
           "librt.so", "ld-linux-x86-64.so", "ld-linux-aarch64.so")


def main() -> int:
    pkg = os.path.dirname(qc.__file__)
    if os.path.realpath(pkg).startswith(os.path.realpath(os.getcwd()) + os.sep + "python"):
        raise SystemExit(f"check_wheel: imported the source tree ({pkg}), not the installed wheel")
    assert qc.HAS_CVODE, "the wheel was built without CVODE"
    model = qc.NewtonEuler(qc.Params())
    tr = qc.simulate(model, qc.luukkonen_pd_initial_state(), qc.PdController(qc.Params()), t_final=5.0, dt=0.01,
                     method="cvode-bdf", control="continuous")
    assert tr.status == "success" and abs(tr.x[-1, 2]) < 0.1, (tr.status, tr.x[-1, 2])
    print(f"check_wheel: simulate cvode-bdf continuous: ok, z(5 s) = {tr.x[-1, 2]:.4f} m, {tr.stats.steps} steps")

    rng = np.random.default_rng(1)
    x0 = 0.2 * rng.uniform(-1, 1, (37, 12))
    finals = {}
    for level in qc.batch_isa_levels():
        qc.set_batch_isa(level)
        finals[level] = qc.rollout(x0, None, 1e-3, 200, controller="pd").final
    for level, final in finals.items():
        assert np.array_equal(final, finals["baseline"]), f"rollout at {level} differs from the baseline"
    print(f"check_wheel: rollout at {', '.join(finals)}: the same bits")

    import gymnasium as gym

    import quadcopter.envs  # noqa: F401  (registers the environments)

    env = gym.make("quadcopter/Hover-v0")
    env.reset(seed=0)
    env.step(env.action_space.sample())
    print("check_wheel: gymnasium env step: ok")

    bad = []
    for name in sorted(os.listdir(pkg)):
        if not name.endswith(".so"):
            continue
        out = subprocess.run(["ldd", os.path.join(pkg, name)], capture_output=True, text=True, check=True).stdout
        for line in out.splitlines():
            lib = os.path.basename(line.strip().split()[0])
            if not lib.startswith(ALLOWED):
                bad.append(f"{name}: {line.strip()}")
    if bad:
        print("check_wheel: shared libraries outside the manylinux set:\n  " + "\n  ".join(bad), file=sys.stderr)
        return 1
    print("check_wheel: the extension objects link only the manylinux set")
    return 0


if __name__ == "__main__":
    sys.exit(main())
