"""The ``allanins`` command line."""
from __future__ import annotations

import argparse
import sys

import numpy as np

from . import __version__
from .allan import oadev


def _demo(args: argparse.Namespace) -> int:
    # A built-in static gyro recording: 4 h at 100 Hz of white rate noise at the ARW of MODEL.md's gyro x
    # (0.021115 deg/sqrt(h)), as angle increments per 10 ms tick.
    rate = 100.0
    n = int(args.hours * 3600 * rate)
    arw_deg_per_sqrt_h = 0.021115
    n_rad_per_sqrt_s = np.deg2rad(arw_deg_per_sqrt_h) / 60.0
    rng = np.random.default_rng(args.seed)
    dtheta = rng.standard_normal(n) * n_rad_per_sqrt_s * np.sqrt(1.0 / rate)
    r = oadev(dtheta, rate=rate, data_type="increment", taus="octave")
    print(f"allanins {__version__}: overlapping Allan deviation of a generated {args.hours:g} h, {rate:g} Hz gyro "
          f"record (white rate noise, ARW {arw_deg_per_sqrt_h} deg/sqrt(h), seed {args.seed})")
    print(f"{'tau, s':>12} {'sigma, deg/h':>14} {'terms':>10} {'ARW = sigma*sqrt(tau), deg/sqrt(h)':>36}")
    for tau, d, k in zip(r.taus, r.dev, r.n):
        sigma_deg_per_h = np.rad2deg(d) * 3600.0
        print(f"{tau:12.2f} {sigma_deg_per_h:14.6g} {k:10d} {np.rad2deg(d * np.sqrt(tau)) * 60.0:36.6f}")
    return 0


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="allanins", description="IMU noise analysis and SINS error propagation.")
    parser.add_argument("--version", action="version", version=f"allanins {__version__}")
    sub = parser.add_subparsers(dest="command", required=True)
    demo = sub.add_parser("demo", help="run the built-in study on generated data")
    demo.add_argument("--hours", type=float, default=4.0, help="length of the generated recording, h (default 4)")
    demo.add_argument("--seed", type=int, default=1, help="random seed (default 1)")
    demo.set_defaults(func=_demo)
    args = parser.parse_args(argv)
    try:
        return args.func(args)
    except (ValueError, TypeError, OSError) as e:
        print(f"allanins: error: {e}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
