"""Noise coefficients: units twin, the round trip through synthesized docs/model.md Table 2 sensors, the
coverage of the fitted 1-sigma intervals over 100 seeds, unresolved gyro bias instability, and the
surface of fit_noise / read_slopes."""
import math

import numpy as np
import pytest

import allanins
from allanins import units

DEG = math.pi / 180.0
# docs/model.md Table 2, converted to SI by the closed forms of its section 2 (independent of units.py)
N_TRUE = np.array([1.2997 / 60, 1.3055 / 60, 1.3086 / 60,
                   0.021115 * DEG / 60, 0.037593 * DEG / 60, 0.0416113 * DEG / 60])
B_TRUE = np.array([3.4345e-3, 3.4428e-3, 3.4472e-3,
                   1.8792e-2 * DEG / 3600, 2.0605e-2 * DEG / 3600, 4.0154e-2 * DEG / 3600])
SENSORS = ["accel"] * 3 + ["gyro"] * 3
FLOOR = math.sqrt(2 * math.log(2) / math.pi)   # 0.6643: Allan deviation of unit flicker noise


def true_floor_b(N, B, tau):
    """B as the fit reports it for white noise N and flicker B: the true curve at tau / 0.6643 (IEEE 952)."""
    return np.sqrt(N ** 2 / tau + B ** 2 * 2 * math.log(2) / math.pi) / FLOOR

needs_synthesis = pytest.mark.skipif(not hasattr(allanins, "synthesize"), reason="built without allanins::spectral")


# ---------------------------------------------------------------- units
@pytest.mark.parametrize("sensor,term,closed", [
    ("gyro", "N", DEG / 60), ("gyro", "B", DEG / 3600), ("gyro", "K", DEG / 3600 / 60),
    ("gyro", "R", DEG / 3600 ** 2), ("gyro", "Q", DEG / 3600),
    ("accel", "N", 1 / 60), ("accel", "B", 1.0), ("accel", "K", 1 / 60), ("accel", "R", 1 / 3600), ("accel", "Q", 1.0),
])
def test_units_twin_matches_closed_forms(sensor, term, closed):
    name, si, factor = units.engineering_unit(sensor, term)
    assert factor == pytest.approx(closed, rel=1e-15)
    assert units.from_engineering(2.5, sensor, term) == pytest.approx(2.5 * closed, rel=1e-15)
    assert units.to_engineering(units.from_engineering(np.array([1.0, 3.0]), sensor, term), sensor, term) == \
        pytest.approx([1.0, 3.0], rel=1e-15)
    assert name and si


def test_units_rejects_unknown_names():
    with pytest.raises(ValueError):
        units.engineering_unit("magnetometer", "N")
    with pytest.raises(ValueError):
        units.engineering_unit("gyro", "X")
    with pytest.raises(ValueError):
        units.data_unit("furlong/fortnight")


# ---------------------------------------------------------------- surface on generated data
def _white_plus_walk(n, rate, N, K, seed, dtype):
    rng = np.random.default_rng(seed)
    tau0 = 1.0 / rate
    a, b = rng.standard_normal(n), rng.standard_normal(n)
    w = np.concatenate([[0.0], np.cumsum(K * math.sqrt(tau0) * a)])[:-1]
    y = N / math.sqrt(tau0) * rng.standard_normal(n) + w + K * math.sqrt(tau0) * (0.5 * a + b / math.sqrt(12))
    return y.astype(dtype)


@pytest.mark.parametrize("dtype", [np.float32, np.float64])
def test_fit_and_read_white_noise(dtype):
    y = np.stack([_white_plus_walk(1 << 18, 100.0, 2e-3, 0.0, s, dtype) for s in (1, 2)], axis=1)
    r = allanins.oadev(y, 100.0)
    fit = allanins.fit_noise(r)
    read = allanins.read_slopes(r)
    for res in (fit, read):
        for t in "QNBKR":
            v = res[t]
            assert v.shape == (2,) and np.all(np.isfinite(v)) and np.all(v > 0)
            assert res.sigma[t].shape == (2,) and np.all(np.isfinite(res.sigma[t]))
            assert res.resolved[t].dtype == bool
        assert np.all(res.resolved.N)
        assert res.N == pytest.approx([2e-3, 2e-3], rel=0.02)
    assert not np.any(fit.resolved.B | fit.resolved.K | fit.resolved.R | fit.resolved.Q)
    assert np.all(np.abs(fit.N - 2e-3) <= 4 * fit.sigma.N)


def test_units_scale_coefficients_and_tables():
    y = _white_plus_walk(1 << 17, 100.0, 1.0, 0.0, 3, np.float64)  # 1 deg/s/sqrt(Hz) if the data are deg/s
    r = allanins.oadev(y, 100.0)
    si = allanins.fit_noise(r)
    deg = allanins.fit_noise(r, unit="deg/s")
    assert deg.N == pytest.approx(si.N * DEG, rel=1e-12)
    assert deg.sensors == ("gyro",)
    text = deg.table(channels=["gx"])
    assert "deg/sqrt(h)" in text and "gx" in text and "<" in text
    eng, _sd, names = deg.in_engineering_units("N")
    assert names == ["deg/sqrt(h)"]
    assert eng[0] == pytest.approx(si.N[0] * DEG / (DEG / 60), rel=1e-12)  # 60 deg/sqrt(h) per deg/sqrt(s)
    assert "SI" in str(si)
    with pytest.raises(ValueError):
        allanins.fit_noise(r, unit="deg/s", sensors="accel")
    with pytest.raises(ValueError):
        allanins.fit_noise(r, unit=["deg/s", "deg/s"])


def test_fit_rejects_other_statistics_and_missing_edf():
    y = _white_plus_walk(4096, 10.0, 1.0, 0.0, 4, np.float64)
    with pytest.raises(ValueError):
        allanins.fit_noise(allanins.mdev(y, 10.0))
    with pytest.raises(ValueError):
        allanins.fit_noise(allanins.oadev(y, 10.0, confidence=None))
    with pytest.raises(TypeError):
        allanins.read_slopes(np.ones(3))


# ---------------------------------------------------------------- the round trip of docs/model.md Table 2
@pytest.fixture(scope="module")
def table2_4h():
    y = allanins.synthesize(1_440_000, 100.0, N=N_TRUE, B=B_TRUE, seed=20181)
    r = allanins.oadev(y, 100.0)
    return r, allanins.fit_noise(r, sensors=SENSORS), allanins.read_slopes(r, sensors=SENSORS), \
        allanins.read_slopes(r, sensors=SENSORS, min_edf=0)


@needs_synthesis
def test_round_trip_table2_4h_at_100hz(table2_4h):
    r, fit, _read, _plain = table2_4h
    print("\n" + fit.table(channels=["acc x", "acc y", "acc z", "gyro x", "gyro y", "gyro z"]))
    # N within 3 % on all six channels, and within its interval's reach
    assert np.all(fit.resolved.N)
    assert np.all(np.abs(fit.N / N_TRUE - 1) < 0.03)
    assert np.all(np.abs(fit.N - N_TRUE) < 4 * fit.sigma.N)
    # accelerometer B within 20 %
    assert np.all(fit.resolved.B[:3])
    assert np.all(np.abs(fit.B[:3] / B_TRUE[:3] - 1) < 0.20)
    # nothing else is claimed
    for t in "QKR":
        assert not np.any(fit.resolved[t])


@needs_synthesis
def test_gyro_bias_instability_is_not_resolved_by_4h(table2_4h):
    r, fit, read, plain = table2_4h
    # docs/model.md section 2: the gyro floors are reached at 2.4 to 7.5 h; a 4 h record does not resolve them
    assert not np.any(fit.resolved.B[3:])
    assert np.all(fit.B[3:] >= B_TRUE[3:])          # the upper bound holds the truth
    assert np.all(np.isfinite(fit.B)) and np.all(np.isfinite(fit.sigma.B))
    # the article's minimum rule overstates it: on the well-determined points (edf >= 5) on every gyro,
    # on every point (the plain rule, whose last points scatter by factors of 2) on average
    assert np.all(read.B[3:] > 1.2 * B_TRUE[3:])
    assert np.mean(plain.B[3:] / B_TRUE[3:]) > 1.5
    assert not np.any(read.resolved.B[3:])


@pytest.mark.slow
@needs_synthesis
def test_coverage_of_the_68_percent_intervals_over_100_seeds():
    # 1 h records, where the accelerometer floors (from about 90 s) span little more than a decade: N's
    # intervals cover as designed; B is resolved in only some records (28-38 of 100 per channel since
    # rule (f) of noise_fit.hpp; 58-71 before it), and where it is, its intervals do not claim more than
    # the record holds (68 % coverage 0.75-0.84: the Cramer-Rao floor and the Gauss-Markov alternative
    # widen them on the records selected), while an unresolved B's 95 % upper bound holds the truth.
    # bench/coverage_fit.py gives the table on 4 h and 24 h records.
    rate, n, seeds = 100.0, 360_000, 100
    hit_n, hit_b, hit_b95 = np.zeros(6), np.zeros(3), np.zeros(3)
    resolved, bound_holds = np.zeros(3), np.zeros(3)
    for s in range(seeds):
        y = allanins.synthesize(n, rate, N=N_TRUE, B=B_TRUE, seed=1000 + s)
        f = allanins.fit_noise(allanins.oadev(y, rate))
        hit_n += np.abs(f.N - N_TRUE) <= f.sigma.N
        # B is the floor of the curve over the supported range / 0.6643: for white noise and flicker, the
        # true curve at the fitted floor's tau (the end of the range), written out here
        tau_f = np.array([f.quality[c].floor_tau for c in range(3)])
        b_floor = true_floor_b(N_TRUE[:3], B_TRUE[:3], tau_f)
        res = f.resolved.B[:3]
        resolved += res
        hit_b += (np.abs(f.B[:3] - b_floor) <= f.sigma.B[:3]) & res
        hit_b95 += (np.abs(f.B[:3] - b_floor) <= 1.96 * f.sigma.B[:3]) & res
        bound_holds += (B_TRUE[:3] <= f.B[:3] + 1.645 * f.sigma.B[:3]) & ~res
    cov_n, cov_b, cov_b95 = hit_n / seeds, hit_b / resolved, hit_b95 / resolved
    bound = bound_holds / (seeds - resolved)
    print(f"\ncoverage N {np.round(cov_n, 2)}  B resolved {resolved} 68 % {np.round(cov_b, 2)} "
          f"95 % {np.round(cov_b95, 2)}  bound {np.round(bound, 2)}")
    assert np.all((cov_n >= 0.55) & (cov_n <= 0.80)), cov_n
    assert np.all(resolved >= 15), resolved
    assert np.all((cov_b >= 0.55) & (cov_b <= 0.92)), cov_b
    assert np.all(cov_b95 >= 0.88), cov_b95
    assert np.all(bound >= 0.9), bound


@needs_synthesis
def test_24h_at_10hz_gyro_bias_instability():
    # The question (bench/README_fit.md, docs/model.md section 2): does a 24 h record at 10 Hz resolve the gyro floors? It does not resolve
    # them to 25 %: the white-noise line meets 0.664 B at 2.4 h (z), 2.9 h (x), 7.5 h (y), and the
    # flicker-dominated band below f_c = B^2 / (2 pi N^2) holds T f_c = 3.6, 3.0 and 1.1 independent
    # Fourier bins of a 24 h record, so even an ideal estimator has a B uncertainty of tens of percent.
    # The Cramer-Rao bound (allanins.bias_instability_precision) puts the best 1-sigma uncertainty of
    # ln B at 0.31, 0.57 and 0.28: no estimator has B within 25 % but by luck (bench/README_fit.md:
    # maximum likelihood on the periodogram lands there in 27 to 60 % of 100 records).
    # What the fit must do: give either a resolved B whose 2-sigma interval holds the truth, or an upper
    # bound that holds it; and bound B tighter than from 4 h.
    crb = [allanins.bias_instability_precision(N_TRUE[3 + c], B_TRUE[3 + c], rate=10.0, duration=86400.0)
           for c in range(3)]
    assert np.all(np.array(crb) > 0.25), crb
    y = allanins.synthesize(864_000, 10.0, N=N_TRUE[3:], B=B_TRUE[3:], seed=20181)
    fit = allanins.fit_noise(allanins.oadev(y, 10.0), sensors="gyro")
    y4 = allanins.synthesize(1_440_000, 100.0, N=N_TRUE[3:], B=B_TRUE[3:], seed=20181)
    fit4 = allanins.fit_noise(allanins.oadev(y4, 100.0), sensors="gyro")
    print("\n24 h at 10 Hz\n" + fit.table(channels=["gyro x", "gyro y", "gyro z"]))
    for c in range(3):
        # B is the floor of the curve over the supported range / 0.6643: the true curve there, written out
        tau_f = fit.quality[c].floor_tau
        b_floor = true_floor_b(N_TRUE[3 + c], B_TRUE[3 + c], tau_f)
        if fit.resolved.B[c]:
            assert abs(fit.B[c] - b_floor) <= 2 * fit.sigma.B[c]
        else:
            assert fit.B[c] + 1.645 * fit.sigma.B[c] >= B_TRUE[3 + c]
    assert np.all(fit.B <= fit4.B)


@pytest.mark.slow
@needs_synthesis
def test_gyro_bias_instability_resolved_where_the_record_holds_it():
    # The record the bound asks for gyro y's B to 12.5 % at 1 sigma (25 % at 2 sigma): about 345 h at
    # 10 Hz. The bound is that of the flicker model; the floors start at 2.4 h (z), 2.9 h (x) and 7.5 h
    # (y) and the points with 5 EDF or more end near 58 h, so a Gauss-Markov process in flicker's place
    # still fits gyro y's floor, and the fit resolves B only where the floor is pinned under both
    # (noise_fit.hpp, rule (f)). Over seeds 20181-20186 B was resolved on 9 of 18 gyros (14 before that
    # rule, gyro y on 1 of 6), every one within 15 % of its truth with a 1-sigma of 1.0-1.3 times the
    # bound. On this seed: gyros x and z resolved, nearly efficient and honest about it; gyro y an upper
    # bound that holds the truth.
    hours = allanins.bias_instability_record_length(N_TRUE[4], B_TRUE[4], rate=10.0, precision=0.125) / 3600.0
    assert 300.0 < hours < 400.0
    n = int(hours * 3600.0 * 10.0)
    y = allanins.synthesize(n, 10.0, N=N_TRUE[3:], B=B_TRUE[3:], seed=20181)
    fit = allanins.fit_noise(allanins.oadev(y, 10.0), sensors="gyro")
    print("\n%.0f h at 10 Hz\n" % hours + fit.table(channels=["gyro x", "gyro y", "gyro z"]))
    for c in range(3):
        crb = allanins.bias_instability_precision(N_TRUE[3 + c], B_TRUE[3 + c], rate=10.0, duration=n / 10.0)
        if c != 1:
            assert fit.resolved.B[c]
            assert 0.8 * crb < fit.sigma.B[c] / fit.B[c] < 1.6 * crb
        assert abs(fit.B[c] / B_TRUE[3 + c] - 1.0) < 0.25
        assert fit.B[c] + 1.645 * fit.sigma.B[c] >= B_TRUE[3 + c]
