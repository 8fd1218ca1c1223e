#!/usr/bin/env python3
"""Can a 24 h record at 10 Hz resolve the gyro bias instability of docs/model.md Table 2 within 25 %?

    PYTHONPATH=build/pypkg python3 bench/study_bias_instability.py --seeds 100

For each gyro of Table 2 (white rate noise N and flicker B, nothing else) and each seed, a record of
--hours at --rate is synthesized and B is estimated two ways:
- allanins.fit_noise on the octave oadev with its intervals (what a user runs): how often B comes out
  resolved, how often within 25 %, and whether the 95 % bound of an unresolved B holds the truth;
- maximum likelihood on the periodogram (Whittle), which is asymptotically efficient: the best any
  method can do with the record.
Both are set against the Cramer-Rao bound of allanins.bias_instability_precision, and the record
length that the bound asks for 25 % at one and at two standard deviations is printed.
"""
from __future__ import annotations

import argparse
import time

import numpy as np

import allanins
from allanins import units

GYROS = {  # docs/model.md Table 2: ARW deg/sqrt(h), bias instability deg/h
    "gyro x": (0.021115, 1.8792e-2),
    "gyro y": (0.037593, 2.0605e-2),
    "gyro z": (0.0416113, 4.0154e-2),
}


def whittle_b(y: np.ndarray, rate: float, n0: float, b0: float) -> float:
    """ML estimate of B from the two-sided periodogram of y under S(f) = N^2 + B^2 / (2 pi f)."""
    n = y.size
    spec = np.fft.rfft(y - y.mean())
    p = (np.abs(spec[1:n // 2]) ** 2) / (n * rate)  # two-sided PSD estimate at f_k = k rate / n
    f = np.arange(1, n // 2) * rate / n
    shapes = np.array([np.ones_like(f), 1.0 / (2.0 * np.pi * f)])
    theta = np.log([n0 * n0, b0 * b0])
    for _ in range(100):  # Fisher scoring on the log-levels; the flicker level may run to 0
        comp = np.exp(theta)[:, None] * shapes
        s = comp.sum(axis=0)
        x = comp / s
        step = np.clip(np.linalg.solve(x @ x.T, x @ (p / s - 1.0)), -3.0, 3.0)
        theta += step
        if theta[1] < np.log(b0 * b0) - 40.0 or np.max(np.abs(step)) < 1e-9:
            break
    return float(np.exp(0.5 * theta[1]))


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=100)
    ap.add_argument("--hours", type=float, default=24.0)
    ap.add_argument("--rate", type=float, default=10.0)
    args = ap.parse_args()
    n = int(round(args.hours * 3600.0 * args.rate))
    names = list(GYROS)
    N = np.array([units.from_engineering(GYROS[k][0], "gyro", "N") for k in names])
    B = np.array([units.from_engineering(GYROS[k][1], "gyro", "B") for k in names])

    ml = np.zeros((args.seeds, 3))
    fit_val = np.zeros((args.seeds, 3))
    fit_sd = np.zeros((args.seeds, 3))
    fit_res = np.zeros((args.seeds, 3), dtype=bool)
    t0 = time.perf_counter()
    for s in range(args.seeds):
        y = allanins.synthesize(n, args.rate, N=N, B=B, seed=1000 + s)
        fit = allanins.fit_noise(allanins.oadev(y, rate=args.rate), sensors="gyro")
        fit_val[s], fit_sd[s], fit_res[s] = fit.B, fit.sigma.B, fit.resolved.B
        ml[s] = [whittle_b(y[:, c], args.rate, N[c], B[c]) for c in range(3)]
    elapsed = time.perf_counter() - t0

    print(f"{args.hours:g} h at {args.rate:g} Hz ({n} samples), {args.seeds} seeds, {elapsed:.0f} s")
    # the ML estimate of B can run to 0 on a record where flicker barely shows, so its spread is given
    # as half the width of the central 68 % of ln(B_ML / B), which a normal law would put at 1 sd
    print(f"{'':8} {'CRB sd(lnB)':>11} {'ML 68%/2':>10} {'ML <25%':>8} {'fit resolved':>12} "
          f"{'fit res. <25%':>13} {'value holds':>11} {'95% bound holds':>15} {'median 95% bound':>16} {'T for 25% 1sd':>13} {'T for 25% 2sd':>13}")
    notes = []
    for c, name in enumerate(names):
        crb = allanins.bias_instability_precision(N[c], B[c], rate=args.rate, duration=n / args.rate)
        log_ml = np.log(np.maximum(ml[:, c], 1e-300) / B[c])
        half68 = 0.5 * float(np.diff(np.percentile(log_ml, [15.865, 84.135]))[0])
        within_ml = np.mean(np.abs(ml[:, c] / B[c] - 1.0) < 0.25)
        res = fit_res[:, c]
        within_fit = np.mean(res & (np.abs(fit_val[:, c] / B[c] - 1.0) < 0.25))
        if res.any():
            r = fit_val[res, c] / B[c]
            notes.append(f"{name}: resolved fits, B / truth: median {np.median(r):.3f}, 68 % half-width of "
                         f"ln(B / truth) {0.5 * np.diff(np.percentile(np.log(r), [15.865, 84.135]))[0]:.3f}")
        unres = ~res
        # an unresolved B: its value is the model's lowest (an upper bound in expectation), and value +
        # 1.645 sigma its 95 % bound
        holds = f"{np.mean(fit_val[unres, c] >= B[c]):.0%}" if unres.any() else "-"
        holds95 = f"{np.mean(fit_val[unres, c] + 1.645 * fit_sd[unres, c] >= B[c]):.0%}" if unres.any() else "-"
        median_bound = f"{np.median((fit_val[unres, c] + 1.645 * fit_sd[unres, c]) / B[c]):.2f}x" if unres.any() else "-"
        t1 = allanins.bias_instability_record_length(N[c], B[c], rate=args.rate, precision=0.25) / 3600.0
        t2 = allanins.bias_instability_record_length(N[c], B[c], rate=args.rate, precision=0.125) / 3600.0
        print(f"{name:8} {crb:11.3f} {half68:10.3f} {within_ml:8.0%} {np.mean(res):12.0%} "
              f"{within_fit:13.0%} {holds:>11} {holds95:>15} {median_bound:>16} {t1:12.0f}h {t2:12.0f}h")
    for line in notes:
        print(line)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
