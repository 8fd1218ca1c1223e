"""The noise fit on synthetic records that are not its model, each with its exact Allan variance written
out here (issue 9): white noise through a first-order low-pass, white noise plus one or two first-order
Gauss-Markov processes, a quantized output, a sinusoid. Each also carries a rate random walk, so that the
curve has a floor inside the record.

The exact Allan variance of a stationary discrete process with autocovariance gamma_j follows from
V(n) = sum_{|j|<n} (n - |j|) gamma_j, the variance of a sum of n samples:
AVAR(m) = (4 V(m) - V(2 m)) / (2 m^2) (the second difference of the running sum). A discrete rate random
walk of step K sqrt(tau0) adds K^2 tau0 (2 m^2 + 1) / (6 m) (the triangle of weights of its steps).
"""
import math

import numpy as np
import pytest
from scipy.signal import lfilter
from scipy.stats import chi2

import allanins

TAU0 = 0.01          # 100 Hz
N_SAMPLES = 1_000_000
SIGMA_W = 0.5        # white rate noise per sample, unit/s: N = 0.05 unit/sqrt(s)
K_RRW = 1e-4         # rate random walk, unit/s/sqrt(s)
FLOOR = math.sqrt(2 * math.log(2) / math.pi)


def _sum_variance(gamma, n):
    j = np.arange(1, n)
    return n * gamma(np.array(0)) + 2.0 * np.sum((n - j) * gamma(j))


def exact_avar(gamma, m):
    m = np.asarray(m, dtype=np.int64)
    v = np.array([(4 * _sum_variance(gamma, k) - _sum_variance(gamma, 2 * k)) / (2.0 * k * k) for k in m])
    return v + K_RRW ** 2 * TAU0 * (2 * m.astype(float) ** 2 + 1) / (6 * m)


def _white(j, var):
    return np.where(np.asarray(j) == 0, var, 0.0)


def _gauss_markov(rng, sigma, T):
    phi = math.exp(-TAU0 / T)
    return lfilter([1.0], [1.0, -phi], rng.standard_normal(N_SAMPLES) * sigma * math.sqrt(1 - phi ** 2))


def make(case, seed):
    """(record, autocovariance of its stationary part, true N, memory of the sensor filter in s)."""
    rng = np.random.default_rng(seed)
    walk = np.cumsum(rng.standard_normal(N_SAMPLES)) * K_RRW * math.sqrt(TAU0)
    white = rng.standard_normal(N_SAMPLES) * SIGMA_W
    n_true, memory = SIGMA_W * math.sqrt(TAU0), 0.0
    if case == "low-pass":
        # y_k = phi y_{k-1} + (1 - phi) w_k: unit gain at DC, time constant 20 ms (a 8 Hz output filter)
        tf = 0.02
        phi = math.exp(-TAU0 / tf)
        y = lfilter([1 - phi], [1, -phi], white)
        def gamma(j):
            return SIGMA_W ** 2 * (1 - phi) / (1 + phi) * phi ** np.abs(j)
        memory = 10 * tf
    elif case == "one Gauss-Markov":
        T, s = 20.0, 0.01
        y = white + _gauss_markov(rng, s, T)
        def gamma(j):
            return _white(j, SIGMA_W ** 2) + s ** 2 * math.exp(-TAU0 / T) ** np.abs(j)
    elif case == "two Gauss-Markov":
        pars = [(0.5, 0.05), (50.0, 0.01)]
        y = white + sum(_gauss_markov(rng, s, T) for T, s in pars)
        def gamma(j):
            return _white(j, SIGMA_W ** 2) + sum(s ** 2 * math.exp(-TAU0 / T) ** np.abs(j) for T, s in pars)
    elif case == "quantized":
        # an output quantized to steps of one standard deviation of its white noise (the ADIS16405's
        # accelerometers): by Widrow's theorem the error is white, uniform, of variance lsb^2 / 12, to
        # within exp(-2 pi^2 sigma^2 / lsb^2) = 3e-9 of the characteristic function
        lsb = SIGMA_W
        y = lsb * np.round((white + walk) / lsb)
        walk = 0.0
        def gamma(j):
            return _white(j, SIGMA_W ** 2 + lsb ** 2 / 12)
        n_true = math.sqrt(SIGMA_W ** 2 + lsb ** 2 / 12) * math.sqrt(TAU0)
    elif case == "sinusoid":
        A, f = 0.05, 0.5
        w = 2 * math.pi * f * TAU0
        y = white + A * np.sin(w * np.arange(N_SAMPLES) + 0.3)
        def gamma(j):
            return _white(j, SIGMA_W ** 2) + A ** 2 / 2 * np.cos(w * np.asarray(j))
    else:
        raise AssertionError(case)
    return np.ascontiguousarray(y + walk), gamma, n_true, memory


CASES = ["low-pass", "one Gauss-Markov", "two Gauss-Markov", "quantized", "sinusoid"]


@pytest.mark.parametrize("case", CASES)
def test_fit_on_a_record_that_is_not_the_model(case):
    y, gamma, n_true, memory = make(case, seed=1)
    r = allanins.oadev(y, 1.0 / TAU0)
    f = allanins.fit_noise(r)
    q = f.quality[0]
    taus, m, edf = np.asarray(r.taus), np.asarray(r.m), np.asarray(r.edf).ravel()
    exact = np.sqrt(exact_avar(gamma, m))
    # N within 3 %
    assert f.resolved.N[0]
    assert abs(f.N[0] / n_true - 1) < 0.03, (f.N[0], n_true)
    # the model curve within 20 % of the exact deviation past the filter's memory, where the record
    # determines the curve (at least 50 degrees of freedom: the sampling sd of a point is then below 10 %)
    sel = (taus >= max(q.tau_lo, memory)) & (edf >= 50)
    assert np.count_nonzero(sel) >= 8
    rel = f.adev(taus[sel])[:, 0] / exact[sel] - 1
    assert np.max(np.abs(rel)) < 0.20, np.round(rel, 3)
    # B at the floor of the exact curve over the range the fit reads it on, within 30 %
    m_dense = np.unique(np.geomspace(q.tau_lo / TAU0, q.floor_tau / TAU0 * 1.5, 120).astype(np.int64))
    m_dense = m_dense[m_dense * TAU0 <= taus[edf >= 5].max()]
    b_exact = np.sqrt(exact_avar(gamma, m_dense)).min() / FLOOR
    assert abs(f.B[0] / b_exact - 1) < 0.30, (f.B[0], b_exact)
    # the output filter is found and left out; a record without one keeps its first point
    if case == "low-pass":
        assert q.excluded_short >= 1 and q.tau_lo >= 0.04
    else:
        assert q.excluded_short == 0
    assert q.adequate


@pytest.mark.parametrize("case", CASES)
def test_an_unresolved_floor_is_bounded_by_the_curve(case):
    # where B is not resolved, B + 1.645 sigma is at least the curve's own 95 % bound on the floor: the
    # lowest chi-squared 95 % upper limit of a fitted point with 5 or more degrees of freedom, / 0.6643
    # (computed here with scipy from the result's deviations and EDFs)
    for seed in (1, 2, 3):
        y = make(case, seed)[0]
        r = allanins.oadev(y, 1.0 / TAU0)
        f = allanins.fit_noise(r)
        if f.resolved.B[0]:
            continue
        taus, dev, edf = np.asarray(r.taus), np.asarray(r.dev).ravel(), np.asarray(r.edf).ravel()
        sel = (taus >= f.quality[0].tau_lo) & (edf >= 5)
        curve = np.min(dev[sel] * np.sqrt(edf[sel] / chi2.ppf(0.05, edf[sel]))) / FLOOR
        assert f.B[0] + 1.6448536269514722 * f.sigma.B[0] >= curve * (1 - 1e-9), (seed, f.B[0], f.sigma.B[0], curve)


def test_the_sinusoid_and_the_gauss_markov_terms_are_found():
    y, _g, _n, _m = make("sinusoid", seed=1)
    f = allanins.fit_noise(allanins.oadev(y, 1.0 / TAU0))
    (amp, freq), = f.sinusoids[0]
    assert abs(freq / 0.5 - 1) < 0.05
    # the sinusoid's amplitude as an increment output sees it: A sin(pi f tau0) / (pi f tau0) (point samples)
    assert abs(amp / 0.05 - 1) < 0.15
    y, _g, _n, _m = make("one Gauss-Markov", seed=1)
    f = allanins.fit_noise(allanins.oadev(y, 1.0 / TAU0))
    (sigma, tc), = f.gauss_markov[0]
    assert 10.0 < tc < 40.0 and abs(sigma / 0.01 - 1) < 0.35
