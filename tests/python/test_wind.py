"""quadcopter.wind: the Dryden realisation's spectrum (Welch) and variance against MIL-F-8785C's
forms, reproducibility by seed, the 1 - cosine gust, sums and bad input."""
import numpy as np
import pytest

import quadcopter as qc

signal = pytest.importorskip("scipy.signal")

SIGMA, SCALE, V = (1.5, 1.0, 0.5), (40.0, 20.0, 5.0), 8.0


def dryden_psd(axis, omega, sigma, L, V):
    """MIL-F-8785C's one-sided temporal forms, written here again from the standard (not read from C++)."""
    a = L * omega / V
    if axis == 0:
        return sigma**2 * 2 * L / (np.pi * V) / (1 + a**2)
    return sigma**2 * L / (np.pi * V) * (1 + 3 * a**2) / (1 + a**2) ** 2


def test_dryden_spectrum_matches_mil_f_8785c_welch():
    d = qc.wind.Dryden(sigma=SIGMA, scale=SCALE, airspeed=V, seed=7)
    dt = 0.05  # a multiple of the grid step: the samples are grid points
    t = np.arange(0.0, d.period, dt)
    u = d.velocity(t)
    f, S = signal.welch(u, fs=1.0 / dt, nperseg=2048, axis=0)  # one-sided, per Hz
    omega, Phi = 2 * np.pi * f, S / (2 * np.pi)  # per rad/s
    for axis in range(3):
        L = SCALE[axis]
        # From a tenth of the corner V/L up to 20 rad/s (a drone's band), in log bands of 1/4 decade.
        lo = max(0.1 * V / L, 10 * omega[1])
        edges = np.logspace(np.log10(lo), np.log10(20.0), 9)
        for a, b in zip(edges[:-1], edges[1:]):
            sel = (omega >= a) & (omega < b)
            assert sel.sum() >= 3
            ratio = Phi[sel, axis].mean() / dryden_psd(axis, omega[sel], SIGMA[axis], L, V).mean()
            # Welch over 19 half-overlapping segments: a few % scatter per band; a wrong L is off 50-100 %.
            assert abs(ratio - 1) < 0.2, (axis, a, b, ratio)  # seed 7: within 8 %
    # The class's own analytic PSD is the same formula.
    om = np.logspace(-2, 2, 50)
    for axis in range(3):
        np.testing.assert_allclose(d.psd(om)[:, axis], dryden_psd(axis, om, SIGMA[axis], SCALE[axis], V), rtol=1e-14)


def test_dryden_variance_is_the_intensity():
    d = qc.wind.Dryden(sigma=SIGMA, scale=SCALE, airspeed=V, seed=1)
    grid = d.velocity(np.arange(0, d.period, d.dt))
    # Parseval: the grid's variance over one period is the realised spectrum's sum, exactly.
    np.testing.assert_allclose(grid.var(axis=0), d.realised_variance, rtol=1e-9)
    np.testing.assert_allclose(grid.mean(axis=0), 0.0, atol=1e-12)
    # sigma^2 less the spectrum below 2 pi / period and above pi / dt: within 2 % here.
    np.testing.assert_allclose(d.realised_variance, np.square(SIGMA), rtol=0.02)
    # And any 200 s stretch of it (a flight): within 25 % (the slow u axis wanders most).
    part = d.velocity(np.arange(100.0, 300.0, 0.01))
    np.testing.assert_allclose(part.std(axis=0), SIGMA, rtol=0.25)


def test_dryden_is_reproducible_by_seed_and_periodic():
    a = qc.wind.Dryden(sigma=SIGMA, scale=SCALE, airspeed=V, seed=5)
    b = qc.wind.Dryden(sigma=SIGMA, scale=SCALE, airspeed=V, seed=5)
    c = qc.wind.Dryden(sigma=SIGMA, scale=SCALE, airspeed=V, seed=6)
    t = np.linspace(0.0, 60.0, 997)
    np.testing.assert_array_equal(a.velocity(t), b.velocity(t))
    assert np.abs(a.velocity(t) - c.velocity(t)).max() > 0.1
    np.testing.assert_allclose(a.velocity(t + a.period), a.velocity(t), atol=1e-12)
    # Continuous: linear between grid points, so a step of 1e-6 s moves it by O(1e-6).
    assert np.abs(a.velocity(t + 1e-6) - a.velocity(t)).max() < 1e-3
    np.testing.assert_array_equal(a.velocity(2.5), a.velocity(np.array([2.5]))[0])
    for t0 in (np.float32(2.5), np.float64(2.5), np.array(2.5)):  # NumPy scalars and 0-d arrays are times
        np.testing.assert_array_equal(a.velocity(t0), a.velocity(2.5))
    np.testing.assert_array_equal(a.velocity(np.int64(3)), a.velocity(3.0))
    z = qc.wind.Dryden(sigma=(0, 0, 0), scale=SCALE, airspeed=V)
    assert not z.velocity(t).any()


def test_gust_is_the_one_minus_cosine_shape():
    g = qc.wind.Gust(amplitude=(2.0, -1.0, 0.5), start=1.0, rise=0.5)
    t = np.array([0.0, 1.0, 1.25, 1.5, 10.0])
    shape = np.array([0.0, 0.0, 0.5, 1.0, 1.0])
    np.testing.assert_allclose(g.velocity(t), shape[:, None] * np.array([2.0, -1.0, 0.5]), atol=1e-15)
    passing = qc.wind.Gust(amplitude=(1, 0, 0), start=0.0, rise=1.0, hold=0.5)
    tt = np.array([0.5, 1.0, 1.5, 2.0, 2.5, 3.0])
    np.testing.assert_allclose(passing.velocity(tt)[:, 0], [0.5, 1.0, 1.0, 0.5, 0.0, 0.0], atol=1e-15)
    # The rise is 1 - cos: smooth (zero slope) at both ends.
    eps = 1e-4
    assert passing.velocity(eps)[0] < 1e-7 and 1 - passing.velocity(1 - eps)[0] < 1e-7


def test_sum_is_the_sum_of_its_parts():
    c = qc.wind.Constant((1.0, 2.0, 0.0))
    g = qc.wind.Gust((0, 0, 1), 0.5, 0.2)
    d = qc.wind.Dryden(sigma=SIGMA, scale=SCALE, airspeed=V, seed=2, period=64.0)
    s = c + g + d
    assert isinstance(s, qc.wind.Sum) and len(s) == 3
    t = np.linspace(0, 5, 101)
    np.testing.assert_allclose(s.velocity(t), c.velocity(t) + g.velocity(t) + d.velocity(t), atol=1e-14)
    np.testing.assert_allclose(qc.wind.Sum([c, s]).velocity(1.0), 2 * c.velocity(1.0) + g.velocity(1.0) + d.velocity(1.0))


@pytest.mark.parametrize("make,match", [
    (lambda: qc.wind.Dryden(sigma=(-1, 1, 1), scale=SCALE, airspeed=V), "sigma"),
    (lambda: qc.wind.Dryden(sigma=SIGMA, scale=(10, 0, 5), airspeed=V), "scale"),
    (lambda: qc.wind.Dryden(sigma=SIGMA, scale=SCALE, airspeed=0.0), "airspeed"),
    (lambda: qc.wind.Dryden(sigma=SIGMA, scale=SCALE, airspeed=V, period=1.0, dt=0.3), "even whole number"),
    # 2 x 10007: a prime factor would make the FFT slow (O(M p)); the error names the next size
    (lambda: qc.wind.Dryden(sigma=SIGMA, scale=SCALE, airspeed=V, period=200.14, dt=0.01),
     "prime factor above 5.*20250 is the next"),
    (lambda: qc.wind.Dryden(sigma=(np.nan, 1, 1), scale=SCALE, airspeed=V), "sigma"),
    (lambda: qc.wind.Gust((1, 0, 0), 0.0, 0.0), "rise"),
    (lambda: qc.wind.Constant((np.inf, 0, 0)), "finite"),
    (lambda: qc.wind.Constant((1, 0)), "3"),
    (lambda: qc.wind.Constant((1, 0, 0)).velocity(np.nan), "finite"),
    (lambda: qc.wind.Constant((1, 0, 0)).velocity(np.zeros((2, 2))), "1-D"),
])
def test_bad_input_is_a_clear_error(make, match):
    with pytest.raises(ValueError, match=match):
        make()
    with pytest.raises(TypeError, match="wind sum holds"):
        qc.wind.Constant((1, 0, 0)) + 3.0


def test_dryden_fleet_reads_one_realisation_at_offsets():
    d = qc.wind.Dryden(sigma=SIGMA, scale=SCALE, airspeed=V, seed=7, period=256.0)
    fleet = d.fleet(4)
    assert [f.offset for f in fleet] == [0.0, 64.0, 128.0, 192.0]
    assert all(f.shares_realisation(d) for f in fleet)
    t = np.arange(0.0, 300.0, 0.37)
    # drone i reads the realisation i period / n later (to the rounding of t / dt + offset / dt)
    np.testing.assert_allclose(fleet[1].velocity(t), d.velocity(t + 64.0), rtol=0, atol=1e-9)
    # a Dryden built with the offset: its own grid, the same bits
    built = qc.wind.Dryden(sigma=SIGMA, scale=SCALE, airspeed=V, seed=7, period=256.0, offset=64.0)
    assert not built.shares_realisation(d)
    np.testing.assert_array_equal(built.velocity(t), fleet[1].velocity(t))
    np.testing.assert_array_equal(d.shifted(64.0).velocity(t), built.velocity(t))
    # every member is the same stationary process: its spectrum is MIL-F-8785C's (the Welch test above)
    g = fleet[2].velocity(np.arange(0.0, 256.0, 0.05))
    f, S = signal.welch(g, fs=20.0, nperseg=1024, axis=0)
    omega, Phi = 2 * np.pi * f, S / (2 * np.pi)
    for axis in range(3):
        sel = (omega > 0.5 * V / SCALE[axis]) & (omega < 20.0)
        ratio = Phi[sel, axis].mean() / dryden_psd(axis, omega[sel], SIGMA[axis], SCALE[axis], V).mean()
        assert abs(ratio - 1) < 0.25, (axis, ratio)
    # two members a quarter period apart: over the period their correlation is the realisation's
    # circular autocorrelation at 64 s, sum_k Phi_k cos(omega_k tau) / sum_k Phi_k, near 0 (64 s >> L / V)
    grid_t = np.arange(25600) * d.dt
    w0, w1 = fleet[0].velocity(grid_t), fleet[1].velocity(grid_t)
    omega_k = 2 * np.pi / d.period * np.arange(1, 12800)
    phi = d.psd(omega_k)
    realised = (phi * np.cos(omega_k * 64.0)[:, None]).sum(axis=0) / phi.sum(axis=0)
    measured = (w0 * w1).sum(axis=0) / np.sqrt((w0 * w0).sum(axis=0) * (w1 * w1).sum(axis=0))
    np.testing.assert_allclose(measured, realised, rtol=0, atol=1e-9)
    assert np.abs(realised).max() < 0.05
    # pickles with its offset (and a pickle from before offsets, six entries, still loads)
    import pickle
    back = pickle.loads(pickle.dumps(fleet[3]))
    assert back.offset == 192.0
    np.testing.assert_array_equal(back.velocity(t), fleet[3].velocity(t))
    old = qc.wind.Dryden.__new__(qc.wind.Dryden)
    old.__setstate__(d.__getstate__()[:6])
    np.testing.assert_array_equal(old.velocity(t), d.velocity(t))
    with pytest.raises(ValueError, match="offset must be finite"):
        qc.wind.Dryden(sigma=SIGMA, scale=SCALE, airspeed=V, offset=float("nan"))
    with pytest.raises(ValueError, match="offset must be finite"):
        d.shifted(float("inf"))
    for bad_n in (0, 25601):
        with pytest.raises(ValueError, match="1 <= n <= grid_size"):
            d.fleet(bad_n)
