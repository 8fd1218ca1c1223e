"""Coverage of fit_noise's intervals and its false components, on records with a known truth (issue 19):
the article's study record (4 h at 100 Hz, docs/model.md Table 2 white noise and flicker), 24 h at 10 Hz,
and the misspecified records of test_fit_misspecified.py. The study itself is bench/coverage_fit.py
(one source for the bench table and these tests); here a few seeds in CI, the full run marked slow.

The bounds are those of the binomial law for the number of channel-records: with n records an
interval of true coverage p covers k ~ Binomial(n, p) of them, so the CI-sized test allows about three
binomial standard deviations around the targets (68 % intervals in 60-76 %, 95 % in 90-98 %).
"""
import math
import os
import sys

import pytest

import allanins

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "bench"))
import coverage_fit  # noqa: E402

needs_synthesis = pytest.mark.skipif(not hasattr(allanins, "synthesize"), reason="built without allanins::spectral")


def _rate(rows, term, z, only_resolved):
    hits, n = coverage_fit.covered(rows, term, z, only_resolved)
    return hits / n if n else float("nan"), n


def _band(p, n, sds=3.0):
    """p +- sds binomial standard deviations of a fraction of n."""
    half = sds * math.sqrt(p * (1.0 - p) / n)
    return p - half, p + half


def _check(rows, spurious_at_most, terms=("N", "B"), false_resolved_at_most=0):
    for w in rows:
        w["N_res"] = True
    for term, only in ((t, t != "N") for t in terms):
        r68, n = _rate(rows, term, coverage_fit.Z68, only)
        r95, _ = _rate(rows, term, coverage_fit.Z95, only)
        if n < 10:
            continue
        lo68, hi68 = _band(0.60, n)[0], _band(0.76, n)[1]
        lo95 = _band(0.90, n)[0]
        assert lo68 <= r68 <= hi68, (term, r68, n)
        assert lo95 <= r95, (term, r95, n)
    # an unresolved B's 95 % upper bound, B + 1.645 sigma, holds the truth
    unresolved = [w for w in rows if not w["B_res"]]
    if len(unresolved) >= 10:
        holds = sum(w["B_true"] <= w["B"] + coverage_fit.Z95_ONE_SIDED * w["sB"] for w in unresolved)
        assert holds / len(unresolved) >= _band(0.95, len(unresolved))[0], (holds, len(unresolved))
    # no term (or, over many seeds, hardly any) called resolved that the record cannot determine
    false_resolved = sum((w["B_res"] and w["crb"] > 0.5) or (w["K_res"] and w["K_true"] == 0.0) or w["QR_res"]
                         for w in rows)
    assert false_resolved <= false_resolved_at_most, false_resolved
    assert sum(w["spurious"] for w in rows) <= spurious_at_most


@needs_synthesis
def test_coverage_on_a_few_seeds():
    # 4 seeds of the study record (24 channel-records) and of each misspecified record (20): the false
    # components at most 3 of 24 (5 % would give 1.2 on average; P(>= 4) below 4 %)
    seeds = range(2000, 2004)
    study = coverage_fit.run_case("study", seeds, None)
    assert sum(w["spurious"] for w in study) <= 3
    rows = study + [w for case in coverage_fit.misspec.CASES for w in coverage_fit.run_case(case, seeds, None)]
    _check(rows, spurious_at_most=5)


@needs_synthesis
def test_a_gauss_markov_floor_is_not_read_as_flicker():
    # white noise, one or two Gauss-Markov processes and K, no flicker: the fit once read the processes'
    # falling tail and a high last point as a flat flicker floor, and called B resolved in 11 of these 40
    # channel-records (20 and 52 of 100 over seeds 1000-1099) at 1.2-1.8 x the true floor with a claimed
    # 1-sigma of 9-12 %. A process in flicker's place fits those curves as well, and B is resolved only
    # where the floor is pinned under both models (noise_fit.hpp, rule (f)); the upper bounds hold.
    seeds = range(2000, 2020)
    rows = [w for case in ("one Gauss-Markov", "two Gauss-Markov") for w in coverage_fit.run_case(case, seeds, None)]
    assert sum(w["B_res"] for w in rows) <= 2
    unresolved = [w for w in rows if not w["B_res"]]
    holds = sum(w["B_true"] <= w["B"] + coverage_fit.Z95_ONE_SIDED * w["sB"] for w in unresolved)
    assert holds >= 0.9 * len(unresolved), (holds, len(unresolved))


@needs_synthesis
@pytest.mark.slow
def test_coverage_over_100_seeds():
    # the bench table (bench/README_fit.md): per case, the targets within three binomial sd (B's coverage
    # where it is resolved in 10 records or more: on the Gauss-Markov records it is resolved in 2 of 100)
    seeds = range(1000, 1100)
    for case in coverage_fit.CASES:
        rows = coverage_fit.run_case(case, seeds, None)
        spurious_limit = 0.05 * len(rows) + 3.0 * math.sqrt(0.05 * 0.95 * len(rows))
        _check(rows, spurious_at_most=spurious_limit, false_resolved_at_most=0.01 * len(rows))
        if case in ("one Gauss-Markov", "two Gauss-Markov"):
            assert sum(w["B_res"] for w in rows) <= 5
