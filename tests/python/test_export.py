"""quadcopter.export (issue 33): the recorded C++ law rebuilt in CasADi, JAX and SymPy equals the engine's
derivative, and the CasADi and JAX Jacobians equal its AutoDiff linearisation, for every model of the
registry (iterated: a model added there is tested here with no edit). Each tool's tests are skipped,
with the reason, when it is not installed."""
import importlib.util

import numpy as np
import pytest

import quadcopter as qc
from quadcopter import _core

REGISTRY = _core.MODEL_REGISTRY
# Every physics switch on (aerodynamics, products of inertia, ground effect and contact, a constant wind,
# motor limits), so each term is in the graph; the papers' own models take only their own physics.
FULL = dict(c_D=(0.02, 0.03, 0.05), k_d=1e-5, k_z=2e-5, k_h=1e-4, k_flap=3e-6, Ixy=1e-4, Ixz=-2e-4, Iyz=5e-5,
            wind=(1.5, -0.7, 0.2), rotor_radius=0.1, ground_stiffness=2000.0, ground_damping=30.0,
            ground_friction=0.6, omega_min=100.0, omega_max=900.0)
PAPERS = ("EulerLagrange", "TangPhelps")
TRIALS = 40
RTOL = 1e-13  # the values
JTOL = 1e-12  # the Jacobians


def _needs(module):
    return pytest.mark.skipif(importlib.util.find_spec(module) is None, reason=f"{module} is not installed "
                              "(pip install 'quadcopter[export]')")


def build(entry):
    """The entry's model with the parameters that switch most of its terms on; a variant with motors
    takes normalised commands (the command map), one with wind a constant wind."""
    root = entry["root"].__name__
    if root in PAPERS:
        return entry["root"](qc.Params())
    params = qc.Params(**FULL, **(dict(motor_offset=150.0, motor_gain=700.0) if entry["motors"] else {}))
    if root == "NewtonEulerInWindField":
        return entry["root"](params, qc.WindField.random(7, 0.3, 0.2, 3.0))
    if root == "LinearModel":
        ne = qc.NewtonEuler(params)
        return entry["root"](*ne.linearize(ne.hover_state(), ne.hover_input()))
    keywords = {"motors": True} if entry["motors"] else {}
    if entry["wind"]:
        keywords["wind"] = qc.wind.Constant((0.5, 0.1, -0.2))
    return entry["root"](params, **keywords)


MODELS = [pytest.param(entry, id=entry["name"]) for entry in REGISTRY]
WINDY = tuple(entry["cls"] for entry in REGISTRY if entry["wind"])


def engine(model, x, u):
    """The engine's derivative at (x, u); at t = 0 for a model flown through a wind (a constant one here)."""
    return model.derivative(0.0, x, u) if isinstance(model, WINDY) else model.derivative(x, u)


def samples(model, graph, rng, n=TRIALS):
    """Random valid states (unit quaternion, rotor speeds inside the limits; heights about the ground)
    and inputs (beyond the motors' limits too: the saturation's selects)."""
    names = list(graph.state_names)
    motors = "w1" in names
    out = []
    for _ in range(n):
        x = rng.uniform(-1.0, 1.0, graph.n_states)
        x[2] = rng.uniform(-0.5, 0.5)
        if "qw" in names:
            q = slice(names.index("qw"), names.index("qw") + 4)
            x[q] /= np.linalg.norm(x[q])
        if motors:
            x[names.index("w1"):names.index("w1") + 4] = rng.uniform(100.0, 900.0, 4)
            u = rng.uniform(-0.2, 1.2, graph.n_inputs)  # commands; w_cmd = 150 + 700 u
        else:
            u = rng.uniform(200.0, 850.0, graph.n_inputs)
        out.append((x, u))
    return out


def assert_close(got, want, rtol, what):
    """Relative to each component, floored at 1e-3 of the largest (components that cancel to ~0)."""
    got, want = np.asarray(got, dtype=float), np.asarray(want, dtype=float)
    scale = np.maximum(np.abs(want), 1e-3 * np.max(np.abs(want)))
    worst = float(np.max(np.abs(got - want) / scale))
    assert worst <= rtol, f"{what}: worst relative difference {worst:.3g} > {rtol:g}"
    return worst


def assert_jacobian(got, want, what):
    """Each row relative to its largest entry (the rows' scales differ by orders of magnitude)."""
    got, want = np.asarray(got, dtype=float), np.asarray(want, dtype=float)
    scale = np.maximum(np.max(np.abs(want), axis=1, keepdims=True), 1e-300)
    worst = float(np.max(np.abs(got - want) / scale))
    assert worst <= JTOL, f"{what}: worst relative difference {worst:.3g} > {JTOL:g}"


@pytest.mark.parametrize("entry", MODELS)
def test_the_graph_is_the_model_s(entry):
    model = build(entry)
    g = qc.export.record(model)
    assert (g.n_states, g.n_inputs) == (model.n_states, 4)
    assert len(g.outputs) == g.n_states and all(0 <= i < len(g.nodes) for i in g.outputs)
    for k, (op, args, _) in enumerate(g.nodes):
        assert all(0 <= a < k for a in args), f"node {k} ({op}) reads a later node"
    ops = {"add": np.add, "sub": np.subtract, "mul": np.multiply, "div": np.divide, "neg": np.negative,
           "sin": np.sin, "cos": np.cos, "tan": np.tan, "sqrt": np.sqrt, "abs": np.abs, "exp": np.exp, "log": np.log,
           "atan2": np.arctan2, "pow": np.power, "if_less": lambda a, b, p, q: p if a < b else q}
    for x, u in samples(model, g, np.random.default_rng(1)):
        assert_close(g.walk(x, u, ops), engine(model, x, u), RTOL, entry["name"])


def test_a_time_varying_wind_is_refused_with_the_reason():
    model = qc.NewtonEuler(qc.Params(), wind=qc.wind.Gust((1.0, 0.0, 0.0), 0.5, 1.0))
    with pytest.raises(ValueError, match="wind depends on time"):
        qc.export.record(model)


@_needs("casadi")
@pytest.mark.parametrize("entry", MODELS)
def test_casadi_equals_the_engine_and_its_jacobian_the_autodiff_one(entry):
    import casadi as ca

    model = build(entry)
    f = qc.export.casadi(model)
    x, u = ca.SX.sym("x", model.n_states), ca.SX.sym("u", 4)
    xd = f(x, u)
    jac = ca.Function("J", [x, u], [ca.jacobian(xd, x), ca.jacobian(xd, u)])
    for k, (xs, us) in enumerate(samples(model, qc.export.record(model), np.random.default_rng(2))):
        assert_close(np.asarray(f(xs, us)).ravel(), engine(model, xs, us), RTOL, entry["name"])
        if k < 10:
            A, B = model.linearize(xs, us)
            JA, JB = (np.asarray(m) for m in jac(xs, us))
            assert_jacobian(JA, A, f"{entry['name']} A")
            assert_jacobian(JB, B, f"{entry['name']} B")


@_needs("jax")
@pytest.mark.parametrize("entry", MODELS)
def test_jax_equals_the_engine_under_jit_vmap_and_jacfwd(entry):
    import jax
    import jax.numpy as jnp

    jax.config.update("jax_enable_x64", True)  # double precision: the engine's
    model = build(entry)
    f = qc.export.jax(model)
    pts = samples(model, qc.export.record(model), np.random.default_rng(3))
    X, U = np.array([p[0] for p in pts]), np.array([p[1] for p in pts])
    want = np.array([engine(model, x, u) for x, u in pts])
    assert_close(jax.vmap(jax.jit(f))(X, U), want, RTOL, f"{entry['name']} vmap(jit)")
    assert_close(f(X[0], U[0]), want[0], RTOL, entry["name"])
    jac = jax.jit(jax.jacfwd(f, argnums=(0, 1)))
    for x, u in pts[:10]:
        A, B = model.linearize(x, u)
        JA, JB = jac(jnp.asarray(x), jnp.asarray(u))
        assert_jacobian(JA, A, f"{entry['name']} A")
        assert_jacobian(JB, B, f"{entry['name']} B")
    # grad of one component is the Jacobian's row
    g = jax.jit(jax.grad(lambda x: f(x, jnp.asarray(U[0]))[3]))(jnp.asarray(X[0]))
    assert_jacobian(np.asarray(g)[None, :], model.linearize(X[0], U[0])[0][3:4], f"{entry['name']} grad")


@_needs("sympy")
@pytest.mark.parametrize("entry", MODELS)
def test_sympy_equals_the_engine(entry):
    import sympy as sp

    model = build(entry)
    g = qc.export.record(model)
    x, u = sp.symbols(f"x0:{g.n_states}"), sp.symbols("u0:4")
    xdot = qc.export.sympy(model, x, u)
    assert xdot.shape == (g.n_states, 1)
    assert xdot.free_symbols <= set(x) | set(u)
    f = sp.lambdify([x, u], xdot, modules="numpy", cse=True)
    for xs, us in samples(model, g, np.random.default_rng(4), n=5):
        with np.errstate(all="ignore"):  # numpy's select evaluates both sides of a Piecewise
            got = np.asarray(f(xs, us), dtype=float).ravel()
        assert_close(got, engine(model, xs, us), RTOL, entry["name"])


@_needs("sympy")
def test_sympy_default_symbols_are_the_state_names():
    import sympy as sp

    xdot = qc.export.sympy(qc.NewtonEuler(qc.Params()))
    names = {s.name for s in xdot.free_symbols}
    assert names <= set(qc.STATE_NAMES) | {"u1", "u2", "u3", "u4"}
    assert xdot[0] == sp.Symbol("vx")  # xi_dot = v_W: the state itself


@_needs("casadi")
def test_a_casadi_nmpc_flies_the_quaternion_model_with_motors_to_a_set_point():
    """examples/python/nmpc_casadi.py: the exported law in an Opti NMPC (multiple shooting, RK4
    intervals, IPOPT), its first command held for each control period of qc.simulate on the engine's
    own model, reaches the set point."""
    import importlib.util
    from pathlib import Path

    path = Path(__file__).resolve().parents[2] / "examples" / "python" / "nmpc_casadi.py"
    spec = importlib.util.spec_from_file_location("nmpc_casadi", path)
    example = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(example)
    out = example.main()
    assert out["error"] < 0.05, out["trajectory"].x[-1, 0:3]
    assert out["speed"] < 0.05
    assert out["converged"] > 0.9, f"IPOPT converged in {out['converged']:.0%} of the periods"
