"""Confidence intervals carried by every Allan result: shapes and dtypes, the chi-squared quantile and
interval against scipy (computed here, independently), Stable32's published intervals for PHASE.DAT
(the NBS 1000-point set, regenerated), noise identification, and cost relative to the deviation."""

import numpy as np
import pytest
from scipy.stats import chi2

import allanins
from allanins import _core
from _nbs import nbs1000

STATS = ["adev", "oadev", "mdev", "tdev", "hdev", "ohdev"]




# Stable32 1.60 output for PHASE.DAT (octave grid, confidence factor 0.683): (m, Min Sigma, Sigma, Max Sigma),
# alpha = 0 on every row, as published in its result files.
STABLE32_PHASE_DAT = {
    "oadev": [(1, 2.8515e-01, 2.9223e-01, 2.9987e-01), (8, 1.0038e-01, 1.0570e-01, 1.1198e-01),
              (64, 3.1755e-02, 3.6237e-02, 4.3377e-02), (128, 2.3045e-02, 2.7674e-02, 3.7027e-02)],
    "adev": [(32, 4.9153e-02, 5.6233e-02, 6.7635e-02), (128, 2.6481e-02, 3.3855e-02, 5.5744e-02)],
    "mdev": [(4, 1.0322e-01, 1.0780e-01, 1.1304e-01), (128, 1.4874e-02, 1.8669e-02, 2.8584e-02)],
    "tdev": [(64, 8.7525e-01, 1.0298e+00, 1.3122e+00)],
    "hdev": [(64, 2.4870e-02, 3.0569e-02, 4.3652e-02), (128, 2.8841e-02, 3.8060e-02, 7.3807e-02)],
    "ohdev": [(32, 4.0664e-02, 4.5095e-02, 5.1382e-02), (128, 2.3761e-02, 2.9147e-02, 4.1367e-02)],
}


@pytest.mark.parametrize("stat", sorted(STABLE32_PHASE_DAT))
def test_stable32_phase_dat(stat):
    y = nbs1000()
    rows = STABLE32_PHASE_DAT[stat]
    r = allanins.deviation(stat, y, rate=1.0, taus=[m for m, *_ in rows])
    for k, (_m, lo, sigma, hi) in enumerate(rows):
        assert r.dev[k] == pytest.approx(sigma, rel=1e-4)
        assert r.alpha[k] == 0
        assert r.dev_lo[k] == pytest.approx(lo, rel=6e-4)
        assert r.dev_hi[k] == pytest.approx(hi, rel=6e-4)


@pytest.mark.parametrize("nu", [0.7, 1.0, 3.3, 12.0, 150.0, 4000.0, 2.5e5, 3e6])
@pytest.mark.parametrize("p", [1e-4, 0.1585, 0.5, 0.8415, 0.9999])
def test_chi2_quantile_matches_scipy(nu, p):
    assert _core.chi2_quantile(p, nu) == pytest.approx(chi2.ppf(p, nu), rel=1e-9)


@pytest.mark.parametrize("dtype", [np.float32, np.float64])
@pytest.mark.parametrize("stat", STATS)
@pytest.mark.parametrize("shape", [(4096,), (4096, 3)])
def test_every_result_carries_intervals(dtype, stat, shape):
    rng = np.random.default_rng(5)
    y = rng.standard_normal(shape).astype(dtype)
    r = allanins.deviation(stat, y, rate=10.0, confidence=0.9)
    assert r.confidence == 0.9
    for a in (r.edf, r.dev_lo, r.dev_hi, r.alpha):
        assert a.shape == r.dev.shape
    assert np.all(r.dev_lo < r.dev) and np.all(r.dev < r.dev_hi)
    assert np.all(np.isfinite(r.edf)) and np.all(r.edf > 0)
    # the chi-squared interval, recomputed here from the EDF with scipy
    lo = r.dev * np.sqrt(r.edf / chi2.ppf(0.95, r.edf))
    hi = r.dev * np.sqrt(r.edf / chi2.ppf(0.05, r.edf))
    np.testing.assert_allclose(r.dev_lo, lo, rtol=1e-8)
    np.testing.assert_allclose(r.dev_hi, hi, rtol=1e-8)
    # white frequency noise: identified as alpha = 0 where the ACF has a few hundred points
    first = r.alpha[:5] if r.alpha.ndim == 1 else r.alpha[:5, :]
    assert np.all(first == 0)


def test_noise_identification_of_power_laws():
    rng = np.random.default_rng(11)
    w = rng.standard_normal(1 << 15)
    for y, alpha in ((np.diff(np.concatenate([[0.0], w])), 2), (w, 0), (np.cumsum(w), -2)):
        r = allanins.oadev(y, 1.0)
        assert np.all(r.alpha[r.m <= 128] == alpha)


def test_phase_rate_and_increment_inputs_agree():
    y = nbs1000()
    x = np.concatenate([[0.0], np.cumsum(y)])
    rr = allanins.oadev(y, 1.0)
    rp = allanins.oadev(x, 1.0, data_type="phase")
    ri = allanins.oadev(y * 0.5, 2.0, data_type="increment")  # increments of a rate y sampled at 2 Hz
    np.testing.assert_array_equal(rr.alpha, rp.alpha)
    np.testing.assert_allclose(rr.dev_lo, rp.dev_lo, rtol=1e-9)
    np.testing.assert_allclose(rr.dev_hi, rp.dev_hi, rtol=1e-9)
    np.testing.assert_array_equal(rr.alpha, ri.alpha)
    np.testing.assert_allclose(rr.edf, ri.edf, rtol=1e-12)


def test_confidence_none_and_bad_levels():
    y = np.random.default_rng(0).standard_normal(1000)
    r = allanins.oadev(y, 1.0, confidence=None)
    assert r.edf is None and r.dev_lo is None and r.dev_hi is None and r.alpha is None and r.confidence is None
    for bad, shown in ((0.0, "0.0"), (1.0, "1.0"), (np.float64(1.5), "1.5"), (-0.2, "-0.2")):
        with pytest.raises(ValueError) as e:
            allanins.oadev(y, 1.0, confidence=bad)
        assert str(e.value) == f"confidence= must be in (0, 1), got {shown}"
    for bad, shown in ((True, "bool True"), ("0.68", "str '0.68'")):
        with pytest.raises(TypeError) as e:
            allanins.oadev(y, 1.0, confidence=bad)
        assert str(e.value) == f"confidence= must be a number, got {shown}"


def test_edf_binding():
    # Greenhall and Riley's Table 2, white FM, long record: 1/edf = (2/3 - 1/(3r)) / r, r = M / m
    n, m = 1_000_001, 1000
    r = (1 + (n - (1 + 2 * m))) / m
    assert _core.edf("oadev", 0, m, n) == pytest.approx(r / (2 / 3 - 1 / (3 * r)), rel=1e-9)
    with pytest.raises(ValueError, match=r"alpha = -3 is outside \[-2, 2\]"):
        _core.edf("oadev", -3, 4, 1000)




@pytest.mark.parametrize("stat,alpha", [("oadev", 0), ("oadev", -1), ("mdev", 2), ("ohdev", -3), ("adev", 1)])
def test_a_given_noise_type_sets_every_edf(stat, alpha):
    # alpha= skips the identification: each point's EDF is Greenhall and Riley's for that alpha at its m,
    # and the bounds the chi-squared interval of that EDF (scipy), the deviations those of the plain call
    y = np.random.default_rng(11).standard_normal((20_000, 2))
    r = allanins.deviation(stat, y, rate=10.0, alpha=alpha)
    plain = allanins.deviation(stat, y, rate=10.0, confidence=None)
    np.testing.assert_array_equal(r.dev, plain.dev)
    assert np.all(r.alpha == alpha)
    for k, m in enumerate(r.m):
        want = _core.edf(_core.Statistic.__members__[stat], alpha, int(m), r.n_phase)
        assert r.edf[k, 0] == pytest.approx(want, rel=1e-12) and r.edf[k, 1] == pytest.approx(want, rel=1e-12)
        e = r.edf[k, 0]
        lo = r.dev[k, 0] * np.sqrt(e / chi2.ppf(0.5 + 0.683 / 2, e))
        hi = r.dev[k, 0] * np.sqrt(e / chi2.ppf(0.5 - 0.683 / 2, e))
        assert r.dev_lo[k, 0] == pytest.approx(lo, rel=1e-6) and r.dev_hi[k, 0] == pytest.approx(hi, rel=1e-6)


@pytest.mark.parametrize("stat", sorted(STABLE32_PHASE_DAT))
def test_a_given_noise_type_gives_stable32s_bounds(stat):
    # Stable32 identified white FM (alpha 0) at every published PHASE.DAT point: given alpha = 0, the
    # bounds must be its published ones, as the identified ones are
    rows = STABLE32_PHASE_DAT[stat]
    r = allanins.deviation(stat, nbs1000(), rate=1.0, taus=[m for m, *_ in rows], alpha=0)
    for k, (_m, lo, _sigma, hi) in enumerate(rows):
        assert r.dev_lo[k] == pytest.approx(lo, rel=6e-4)
        assert r.dev_hi[k] == pytest.approx(hi, rel=6e-4)


def test_a_given_noise_type_is_checked():
    y = np.random.default_rng(12).standard_normal(5_000)
    with pytest.raises(ValueError, match="alpha"):
        allanins.oadev(y, rate=1.0, alpha=-3)            # the Allan deviation takes 2 .. -2
    with pytest.raises(ValueError, match="confidence"):
        allanins.oadev(y, rate=1.0, alpha=0, confidence=None)
    with pytest.raises(TypeError, match="alpha"):
        allanins.oadev(y, rate=1.0, alpha=0.5)
    with pytest.raises(TypeError, match="alpha"):
        allanins.oadev(y, rate=1.0, alpha=True)
