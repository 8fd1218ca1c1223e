"""A floor that a rate random walk hides (issue 19 item 1): B is called resolved only where the record
determines it.

Thirty minutes at 100 Hz of an accelerometer with white noise N = 0.05 m/s/sqrt(h), flicker
B = 2e-4 m/s^2 and a rate random walk K = 0.02 m/s^2/sqrt(h): the Allan deviation's minimum is where
white noise and K cross (tau = sqrt(3) N / K, about 4 s), sqrt(2 N K / sqrt(3)), some 4 times the
flicker's floor 0.6643 B. The Cramer-Rao bound of :func:`allanins.bias_instability_precision` at the true
N, B and K gives sd(ln B) of about 0.5 for this record (0.13 if K is left out): no estimator knows B to
better than a factor of 1.6. The fit once called B resolved in every channel-record, at 4.2-4.6 x the
truth with a claimed 1-sigma of 3 %. It must either report B unresolved, its value then a 95 % upper
bound (value + 1.645 sigma) that holds the truth, or give an interval that holds it.
"""
import math

import pytest

import allanins
from allanins import units

needs_synthesis = pytest.mark.skipif(not hasattr(allanins, "synthesize"), reason="built without allanins::spectral")

RATE = 100.0
SAMPLES = int(30 * 60 * RATE)
N = units.from_engineering(0.05, "accel", "N")     # m/s/sqrt(h) -> m/s/sqrt(s)
B = units.from_engineering(2e-4, "accel", "B")     # m/s^2
K = units.from_engineering(0.02, "accel", "K")     # m/s^2/sqrt(h) -> m/s^2/sqrt(s)
FLOOR = math.sqrt(2.0 * math.log(2.0) / math.pi)


def fits(k, seeds):
    for seed in seeds:
        x = allanins.synthesize(SAMPLES, RATE, N=[N] * 3, B=[B] * 3, K=[k] * 3, seed=seed)
        yield allanins.fit_noise(allanins.oadev(x, RATE))


def test_the_record_cannot_determine_b():
    # the premise, from the planning module's bound: with K the record holds too few flicker bins
    duration = SAMPLES / RATE
    assert allanins.bias_instability_precision(N, B, rate=RATE, duration=duration, K=K) > 0.5
    assert allanins.bias_instability_precision(N, B, rate=RATE, duration=duration) < 0.2
    # (and the curve's minimum is K's crossing with white noise, sqrt(2 N K / sqrt(3)), about 4.3 x the
    # flicker floor 0.6643 B for these constants)


@needs_synthesis
def test_b_hidden_by_k_is_an_upper_bound_that_holds_the_truth():
    checked = 0
    for fit in fits(K, range(1, 5)):
        for c in range(3):
            b, sd = fit.B[c], fit.sigma.B[c]
            # the bound says sd(ln B) > 0.5: a "resolved" B here is a claim the record cannot back
            assert not fit.resolved.B[c], (b / B, sd / b)
            assert b + 1.645 * sd >= B, (b / B, sd / b)
            checked += 1
    assert checked == 12


@needs_synthesis
def test_b_is_still_resolved_where_k_is_absent():
    # the same record without K: the flicker floor shows from about 40 s (bound 0.13). B as the fit
    # defines it is the true curve's floor over the supported range / 0.6643, for white noise and flicker
    # the curve at the fitted floor's tau (test_noise.py). Where resolved, its interval holds it (at 3
    # sigma: ln B from a few flicker bins has a heavy upper tail); where not, its 95 % upper bound does.
    # The floor spans about a decade (40-330 s), over which a Gauss-Markov process in flicker's place fits
    # as well in most records, and B is resolved only where the floor is pinned under both models
    # (noise_fit.hpp, rule (f)): over seeds 1-20, 24 of 60 channel-records (42 before that rule)
    resolved = 0
    for fit in fits(0.0, range(1, 5)):
        for c in range(3):
            if fit.resolved.B[c]:
                resolved += 1
                tau = fit.quality[c].floor_tau
                b_floor = math.sqrt(N ** 2 / tau + (FLOOR * B) ** 2) / FLOOR
                assert abs(fit.B[c] - b_floor) <= 3.0 * fit.sigma.B[c], (fit.B[c] / b_floor, fit.sigma.B[c] / fit.B[c])
            else:
                assert B <= fit.B[c] + 1.645 * fit.sigma.B[c]
    assert resolved >= 3
