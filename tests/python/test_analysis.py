"""Both papers' models and their analysis: Euler-Lagrange, Tang-Phelps, linearisation, LQR."""
import numpy as np
import pytest
from scipy.linalg import solve_continuous_are

import quadcopter as qc

PRINTED_EIGS = np.array([-0.4060 + 0.7499j, -0.4060 - 0.7499j, -0.0599, -0.8997 + 0.4991j, -0.8997 - 0.4991j,
                         -0.5310, -0.7864 + 0.2218j, -0.7864 - 0.2218j, -0.6126 + 1.1457j, -0.6126 - 1.1457j,
                         -1.0607 + 0.1598j, -1.0607 - 0.1598j])



def test_euler_lagrange_equals_newton_euler_on_random_states():
    p = qc.Params(Ixx=4e-3)
    ne, el = qc.NewtonEuler(p), qc.EulerLagrange(p)
    rng = np.random.default_rng(3)
    for _ in range(100):
        x = rng.uniform(-2, 2, 12)
        x[7] = rng.uniform(-1.3, 1.3)
        w = rng.uniform(500, 750, 4)
        y = qc.to_euler_lagrange_state(x)
        np.testing.assert_allclose(qc.to_newton_euler_state(y), x, rtol=1e-13, atol=1e-13)
        f_ne, f_el = ne.derivative(x, w), el.derivative(y, w)
        np.testing.assert_allclose(f_el[:9], f_ne[:9], rtol=1e-12, atol=1e-12)
        # eta_ddot by differentiating eta_dot = W^-1(eta) w_B along the Newton-Euler flow
        h = 1e-6
        def eta_dot(s):
            return qc.body_to_euler_rates(s[6:9]) @ s[9:12]
        num = (eta_dot(x + h * f_ne) - eta_dot(x - h * f_ne)) / (2 * h)
        np.testing.assert_allclose(f_el[9:], num, rtol=1e-6, atol=1e-6)


def test_tang_phelps_model_and_printed_matrices_versus_exact_jacobian():
    tp = qc.TangPhelps(qc.Params())
    A_p, B_p, X0 = qc.tang_phelps_printed_linearization()
    assert X0[1] == 1.0 and X0[8] == pytest.approx(np.pi / 4)
    np.testing.assert_allclose(tp.derivative(X0, tp.hover_input()), 0.0, atol=1e-13)
    A, B = tp.linearize(np.zeros(12), tp.hover_input(), squared_inputs=True)
    # Rows the paper gets right: kinematics, drag, and y against theta.
    np.testing.assert_allclose(A[:3], A_p[:3])
    np.testing.assert_allclose(A[6:], A_p[6:])
    np.testing.assert_allclose(np.diag(A)[3:6], -0.25 / 0.468, rtol=1e-15)
    np.testing.assert_allclose(A[4, 7], -9.81, rtol=1e-12)
    # The printed A(6,7) = -2.45 has no counterpart: dz_ddot/dphi = 0 at hover (erratum TP7).
    assert A[5, 6] == 0.0 and A_p[5, 6] == -2.45
    # B: the exact entries are k/m, l k/I and b/I; none of the printed ones is (erratum TP8).
    p = tp.params
    np.testing.assert_allclose(B[5], p.k / p.m)
    np.testing.assert_allclose(B[9], p.l * p.k / p.Ixx * np.array([1, 0, -1, 0]), atol=1e-20)
    np.testing.assert_allclose(B[11], p.b / p.Izz * np.array([1, -1, 1, -1]))
    assert B[3, 0] == 0.0 and B_p[3, 0] == 0.0637


def test_tang_phelps_lqr_eigenvalues_and_controllability():
    A, B, _ = qc.tang_phelps_printed_linearization()
    assert qc.matrix_rank(qc.controllability_matrix(A, B)) == 12
    K, P, eigs = qc.lqr(A, B, np.eye(12), np.eye(4))
    remaining = list(eigs)
    for lam in PRINTED_EIGS:
        j = int(np.argmin(np.abs(np.array(remaining) - lam)))
        got = remaining.pop(j)
        assert abs(got.real - lam.real) <= 5e-5 and abs(got.imag - lam.imag) <= 5e-5, (got, lam)
    rep = qc.stability(A)
    assert isinstance(rep, qc.StabilityReport) and rep.classification == "unstable"
    np.testing.assert_allclose(rep.minimal_polynomial, [1, 0.5342, 0, 0, 0], atol=1e-9)
    assert rep.eigenvalues.shape == (12,) and rep.eigenvalues.dtype == complex
    assert sum(e.algebraic_multiplicity for e in rep.distinct) == 12
    zero = [e for e in rep.distinct if abs(e.value) < 1e-9]
    assert len(zero) == 1 and zero[0].index == 3  # s^3 (s + 0.5342): a Jordan block of size 3 at 0
    assert "unstable" in repr(rep)
    with pytest.raises(AttributeError):
        rep.classification = "stable"


@pytest.mark.parametrize("seed", range(5))
def test_lqr_agrees_with_scipy(seed):
    rng = np.random.default_rng(seed)
    n, m = 8, 3
    A = rng.normal(size=(n, n))
    B = rng.normal(size=(n, m))
    C = rng.normal(size=(n, n))
    Q = C @ C.T + 1e-3 * np.eye(n)
    D = rng.normal(size=(m, m))
    R = D @ D.T + 0.1 * np.eye(m)
    K, P, eigs = qc.lqr(A, B, Q, R)
    P_ref = solve_continuous_are(A, B, Q, R)
    np.testing.assert_allclose(P, P_ref, rtol=1e-8, atol=1e-10)
    np.testing.assert_allclose(K, np.linalg.solve(R, B.T @ P_ref), rtol=1e-8, atol=1e-10)
    assert np.all(eigs.real < 0)


def test_exact_tang_phelps_linearisation_is_not_controllable():
    """At theta = 0 the 3-1-3 angles are singular: x_ddot ~ sin(theta) sin(psi) has no first-order
    dependence on any state or input, so x cannot be steered at hover (erratum TP9)."""
    tp = qc.TangPhelps(qc.Params())
    A, B = tp.linearize(np.zeros(12), tp.hover_input(), squared_inputs=True)
    assert np.all(A[3, [6, 7, 8, 9, 10, 11]] == 0) and np.all(B[3] == 0)
    assert qc.matrix_rank(qc.controllability_matrix(A, B)) == 10
    with pytest.raises(ValueError, match="not stabilisable"):
        qc.lqr(A, B, np.eye(12), np.eye(4))


def test_lqr_on_an_ill_scaled_exact_jacobian():
    """Squared-speed inputs make B ~ 1e-5; with R = 1e-10 the Hamiltonian is badly scaled (SciPy 1.17's
    ordered QZ gives up on it). The same problem in rotor-speed units is well scaled and has the same P,
    so SciPy can check it there."""
    model = qc.NewtonEuler(qc.Params())
    w_h = qc.hover_speed()
    A, B_u = model.linearize(np.zeros(12), model.hover_input(), squared_inputs=True)
    _, B_w = model.linearize(np.zeros(12), model.hover_input())
    Q, R_u = np.eye(12), np.eye(4) * 1e-10
    R_w = R_u * (2 * w_h) ** 2
    K_u, P_u, eigs = qc.lqr(A, B_u, Q, R_u)
    P_ref = solve_continuous_are(A, B_w, Q, R_w)
    np.testing.assert_allclose(P_u, P_ref, rtol=1e-8, atol=1e-12)
    residual = A.T @ P_u + P_u @ A - P_u @ B_u @ np.linalg.solve(R_u, B_u.T @ P_u) + Q
    assert np.linalg.norm(residual) < 1e-8 * np.linalg.norm(P_u)
    assert np.all(eigs.real < 0)


@pytest.mark.parametrize(
    "args, match",
    [
        ((np.eye(2), np.zeros((3, 1)), np.eye(2), np.eye(1)), r"B must have shape \(2, m\)"),
        ((np.eye(2), np.ones((2, 1)), np.array([[1, 2], [0, 1.0]]), np.eye(1)), "Q must be symmetric"),
        ((np.eye(2), np.ones((2, 1)), -np.eye(2), np.eye(1)), "positive semi-definite"),
        ((np.eye(2), np.ones((2, 1)), np.eye(2), -np.eye(1)), "R must be positive definite"),
        ((np.diag([1.0, -1]), np.array([[0.0], [1]]), np.eye(2), np.eye(1)), "not stabilisable"),
        ((np.array([[0, 1], [-1, 0.0]]), np.array([[0.0], [1]]), np.zeros((2, 2)), np.eye(1)), "not seen by Q"),
        ((np.eye(2), np.ones(2), np.eye(2), np.eye(1)), "B must be a 2-D array"),
        ((np.eye(2) * np.nan, np.ones((2, 1)), np.eye(2), np.eye(1)), "A must be finite"),
    ],
)
def test_lqr_refuses_bad_problems(args, match):
    with pytest.raises(ValueError, match=match):
        qc.lqr(*args)



def test_lqr_raises_where_the_riccati_solution_overflows():
    """Found by the fuzzer (make fuzz): R near DBL_MAX with Q = -DBL_MIN (semi-definite to rounding) on an
    unstable scalar plant overflowed P and K to inf while A - B K still looked stable; now a RuntimeError."""
    A, B = np.array([[1.1372383865655635]]), np.array([[1.1372549019607843]])
    with pytest.raises(RuntimeError, match="not finite; the problem is too ill-conditioned"):
        qc.lqr(A, B, np.array([[-2.2250738585072014e-308]]), np.array([[9.235207869292679e+307]]))

def test_hover_lqr_returns_nonlinear_model_to_hover():
    """Tang & Phelps' initial condition, exact Newton-Euler linearisation, flown on the nonlinear model."""
    model = qc.NewtonEuler(qc.Params())
    ctrl, P, eigs = qc.design_hover_lqr(model, np.eye(12), np.eye(4) / 20.0**2)
    assert np.all(eigs.real < 0) and ctrl.K.shape == (4, 12)
    x0 = np.zeros(12)
    x0[1], x0[8] = 1.0, np.pi / 4
    traj = qc.simulate(model, x0, ctrl, t_final=20.0, dt=1e-2)
    assert np.linalg.norm(traj.x[-1]) < 1e-4
    i10 = int(round(10.0 / 1e-2))
    assert np.linalg.norm(traj.x[i10, :3]) < 5e-3 and abs(traj.x[i10, 8]) < 5e-3
    ctrl_u, P_u, _ = qc.design_hover_lqr(model, np.eye(12), np.eye(4) / 20.0**2 / (2 * qc.hover_speed())**2,
                                         squared_inputs=True)
    np.testing.assert_allclose(P_u, P, rtol=1e-9)
    assert ctrl_u.squared_inputs and not ctrl.squared_inputs


def test_tang_phelps_section_3_2_simulations():
    """Appendix A: X0, 10 s, 501 samples; uncontrolled and LQR-controlled, on the printed matrices."""
    A, B, X0 = qc.tang_phelps_printed_linearization()
    t, x, u = qc.linear_response(A, B, np.zeros((4, 12)), X0, 10.0, 501)
    assert t.shape == (501,) and x.shape == (501, 12) and u.shape == (501, 4)
    np.testing.assert_array_equal(x[-1], X0)  # X0 is an equilibrium of the printed A (erratum TP10)
    K, _, _ = qc.lqr(A, B, np.eye(12), np.eye(4))
    t, x, u = qc.linear_response(A, B, K, X0, 10.0, 501)
    assert np.linalg.norm(x[300, :3]) < 5e-3 and np.linalg.norm(x[300, 6:9]) < 5e-3  # settled by 6 s
    assert np.linalg.norm(x[400, 3:6]) < 1e-2  # velocities zero by 8 s
    np.testing.assert_allclose(u, -x @ K.T, atol=1e-15)
    with pytest.raises(ValueError, match="n_samples"):
        qc.linear_response(A, B, K, X0, 10.0, 1)
