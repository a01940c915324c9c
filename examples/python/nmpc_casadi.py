"""A nonlinear MPC in CasADi on the engine's own law: the quaternion model with motors flown to a set point.

    python examples/python/nmpc_casadi.py          # needs: pip install 'quadcopter[export]'

``qc.export.casadi`` gives the C++ derivative as a CasADi Function (no copy of the law in Python); an
``Opti`` problem over 20 RK4 intervals of 50 ms (multiple shooting, IPOPT) plans the rotor commands,
and ``qc.simulate`` flies the engine's model with the plan's first command held for each 50 ms period
(the warm start of the next period: the plan shifted by one interval). Run by
tests/python/test_export.py (``main`` returns the flight and the figures it prints).
"""
import casadi as ca
import numpy as np

import quadcopter as qc


def main(target=(0.5, -0.3, 0.4), t_final: float = 4.0, horizon: int = 20, h: float = 0.05) -> dict:
    model = qc.NewtonEulerQuaternion(qc.Params(omega_max=900.0), motors=True)
    f = qc.export.casadi(model)  # f(x, u) -> xdot, the C++ law
    n, w_h = model.n_states, float(model.hover_input()[0])
    xs, us = ca.SX.sym("x", n), ca.SX.sym("u", 4)
    k1 = f(xs, us)
    k2 = f(xs + h / 2 * k1, us)
    k3 = f(xs + h / 2 * k2, us)
    k4 = f(xs + h * k3, us)
    step = ca.Function("step", [xs, us], [xs + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)])

    target = np.asarray(target, dtype=float)
    opti = ca.Opti()
    # The commands relative to hover (IPOPT's scaling: the speeds are ~600 rad/s, the positions ~1 m).
    X, V, x0 = opti.variable(n, horizon + 1), opti.variable(4, horizon), opti.parameter(n)
    cost = 0
    for k in range(horizon + 1):
        # position, velocity, the quaternion's vector part (level attitude), body rates
        cost += 10 * ca.sumsqr(X[0:3, k] - target) + 2 * ca.sumsqr(X[3:6, k]) + 10 * ca.sumsqr(X[7:10, k])
        cost += ca.sumsqr(X[10:13, k])
        if k < horizon:
            cost += 0.1 * ca.sumsqr(V[:, k] - 1.0)
            opti.subject_to(X[:, k + 1] == step(X[:, k], w_h * V[:, k]))
    opti.subject_to(X[:, 0] == x0)
    opti.subject_to(opti.bounded(0.0, V, 900.0 / w_h))  # the commands within [0, omega_max]
    opti.minimize(cost)
    # The last iterate is flown when IPOPT stops early, as a real-time NMPC does.
    opti.solver("ipopt", {"print_time": False},
                {"print_level": 0, "sb": "yes", "max_iter": 300, "tol": 1e-6, "acceptable_tol": 1e-4,
                 "acceptable_iter": 3})
    guess = {"X": np.tile(model.hover_state()[:, None], (1, horizon + 1)), "V": np.ones((4, horizon))}
    solved = []

    def nmpc(t, x):
        opti.set_value(x0, x)
        opti.set_initial(X, guess["X"])
        opti.set_initial(V, guess["V"])
        sol = opti.solve_limited()  # a stop at max_iter still gives its iterate
        solved.append(sol.stats()["success"])
        Xs, Vs = sol.value(X), sol.value(V)
        guess["X"], guess["V"] = np.hstack([Xs[:, 1:], Xs[:, -1:]]), np.hstack([Vs[:, 1:], Vs[:, -1:]])
        return w_h * Vs[:, 0]

    traj = qc.simulate(model, model.hover_state(), nmpc, t_final=t_final, dt=1e-3, method="rk4", control_dt=h)
    error = float(np.linalg.norm(traj.x[-1, 0:3] - target))
    speed = float(np.linalg.norm(traj.x[-1, 3:6]))
    print(f"NMPC ({horizon} x {1e3 * h:.0f} ms, IPOPT) to {target} m: after {t_final:.1f} s the position error is "
          f"{100 * error:.1f} cm, the speed {100 * speed:.1f} cm/s; IPOPT converged in {np.mean(solved):.0%} of "
          f"the {len(solved)} periods")
    return {"trajectory": traj, "error": error, "speed": speed, "converged": float(np.mean(solved))}


if __name__ == "__main__":
    main()
