"""Compare allanins' covariance propagation with python-ins (pyins) covariance analysis on the paper
scenario, timing both in the same run and printing the ratio.

pyins has no simplified article model; its covariance analysis is the feedforward (linearised)
Kalman filter run without measurements along a nominal trajectory, over a full local-level error
model (Earth rotation, Coriolis, Schuler feedback, vertical channel). So the two agree only to the
3-9 % by which that model differs from the simplified one over 600 s (MODEL.md section 5).

The common ground used here: bias instabilities as random constants (pyins bias_sd), VRW / ARW as
white noise (pyins noise). Scale factors are left out: the paper scenario applies them to the
kinematic acceleration, pyins to the whole specific force. The geographic frame of MODEL.md
(x north, y up, z east) maps onto pyins' NED as north = x, east = z, down = -y.

Usage:
    pip install python-ins      # (and its numba, scipy, pandas)
    PYTHONPATH=build-ins/pypkg python bench/compare_ins.py [--repeat 3] [--pyins-step 0.1]
"""
import argparse
import time

import numpy as np

import allanins


def allanins_run(repeat):
    traj, sensor = allanins.paper_scenario()
    sensor.accel_scale_factor[:] = 0.0
    sensor.gyro_scale_factor[:] = 0.0
    best = np.inf
    for _ in range(repeat):
        t0 = time.perf_counter()
        r = allanins.propagate(traj, sensor, t_end=600.0, dt=0.01, mode="covariance")
        best = min(best, time.perf_counter() - t0)
    return best, r.at([100.0, 200.0, 300.0, 400.0, 500.0, 600.0]), sensor


def pyins_run(sensor, step, repeat):
    import pandas as pd  # noqa: F401  (pyins needs it)
    from pyins import filters, inertial_sensor, measurements, sim

    dt = 0.01
    t = np.arange(0, 600.0 + dt / 2, dt)
    vx = 350.0 - 0.5 * t
    vy = 10.0 + 0.1 * t
    velocity_n = np.column_stack([vx, np.zeros_like(t), -vy])       # NED
    rph = np.zeros((len(t), 3))                                         # level, heading north
    trajectory, imu = sim.generate_imu(t, [55.0, 37.0, 1000.0], rph, velocity_n, sensor_type="increment")
    ned = lambda v: np.array([v[0], v[2], v[1]])  # body x forward, y up, z right -> x fwd, y right, z down magnitudes
    gyro = inertial_sensor.EstimationModel(bias_sd=ned(np.array(sensor.gyro_bias_instability)),
                                           noise=ned(np.array(sensor.gyro_arw)))
    accel = inertial_sensor.EstimationModel(bias_sd=ned(np.array(sensor.accel_bias_instability)),
                                            noise=ned(np.array(sensor.accel_vrw)))
    # pyins 1.0.1 fails on an empty measurement list; one position fix after the end is never used
    never = trajectory[["lat", "lon", "alt"]].iloc[[-1]].copy()
    never.index = [1e9]
    fixes = [measurements.Position(never, 1.0)]
    best = np.inf
    for i in range(repeat):
        t0 = time.perf_counter()
        res = filters.run_feedforward_filter(trajectory, trajectory, 0.0, 0.0, 0.0, 0.0, gyro_model=gyro,
                                             accel_model=accel, measurements=fixes, time_step=step)
        elapsed = time.perf_counter() - t0
        if i > 0 or repeat == 1:  # the first call includes numba compilation
            best = min(best, elapsed)
    sd = res.trajectory_sd
    rows = [sd.index.get_indexer([tt], method="nearest")[0] for tt in (100, 200, 300, 400, 500, 600)]
    cols = [c for c in ("north", "east", "down") if c in sd.columns]
    return best, sd.iloc[rows][cols].to_numpy()


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--pyins-step", type=float, default=0.1, help="pyins covariance time step, s")
    args = ap.parse_args()
    t_a, tab, sensor = allanins_run(args.repeat)
    print("allanins covariance, paper scenario (no scale factors), 600 s at 10 ms:")
    print(f"  time {t_a * 1e3:.2f} ms (best of {args.repeat})")
    print("  1-sigma position, m (x north, y up, z east):")
    for tt, s in zip(tab.t, tab.dS):
        print(f"    {tt:5.0f} s  {s[0]:10.2f} {s[1]:10.2f} {s[2]:10.2f}")
    try:
        t_p, sd = pyins_run(sensor, args.pyins_step, max(2, args.repeat))
    except ImportError as exc:
        print(f"python-ins is not available ({exc}); install it with `pip install python-ins`.")
        return
    print(f"pyins run_feedforward_filter (covariance analysis, time_step {args.pyins_step} s):")
    print(f"  time {t_p * 1e3:.1f} ms (best of {max(2, args.repeat) - 1}, after numba compilation)")
    print("  1-sigma position, m (north, east, down):")
    for tt, s in zip(tab.t, sd):
        print(f"    {tt:5.0f} s  " + " ".join(f"{v:10.2f}" for v in s))
    print(f"time ratio pyins / allanins: {t_p / t_a:.1f}")
    ours = np.column_stack([tab.dS[:, 0], tab.dS[:, 2], tab.dS[:, 1]])
    if sd.shape[1] == 3:
        print("ratio of 1-sigma, allanins / pyins (north, east, down):")
        for tt, a, b in zip(tab.t, ours, sd):
            print(f"    {tt:5.0f} s  " + " ".join(f"{x / y:10.3f}" for x, y in zip(a, b)))


if __name__ == "__main__":
    main()
