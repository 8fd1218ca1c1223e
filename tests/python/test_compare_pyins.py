"""allanins' local-level model against python-ins 1.0.1 (skipped when python-ins is not installed):

- its covariance analysis (`filters.run_feedforward_filter` without measurements) on the trajectories of
  issue 10, fed from the same arrays, horizontal 1-sigma source by source (bias, ARW, VRW);
- its own nonlinear strapdown integration (`strapdown.Integrator`) of IMU data with a constant
  accelerometer bias, which decides between the two linear models where they differ.

The comparison code is bench/compare_ins.py (one source for the bench and the test)."""
import os
import sys
import warnings

import numpy as np
import pytest

pytest.importorskip("pyins")

import allanins  # noqa: E402

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "bench"))
import compare_ins  # noqa: E402


@pytest.fixture(scope="module")
def rows():
    # 60 s samples keep the test quick (pyins takes ~10 ms a step); exact here, see compare()
    times = {"stationary": [3600.0, 7200.0, 10800.0, 14340.0], "east": [900.0, 1800.0, 2700.0, 3540.0]}
    return compare_ins.compare(times, step=60.0)


def test_stationary_4h_at_55n_matches_source_by_source(rows):
    for name, src, t, ours, theirs, ratio in rows:
        if name == "stationary":
            assert abs(ratio - 1) < 0.03, (src, t, ours, theirs)


def test_eastbound_1h_matches_within_3_percent_source_by_source(rows):
    # every source against pyins' covariance, but the accelerometer bias: see the next test
    for name, src, t, ours, theirs, ratio in rows:
        if name == "east" and src != "accel bias":
            assert abs(ratio - 1) < 0.03, (src, t, ours, theirs)


def test_eastbound_accel_bias_against_pyins_own_nonlinear_integration(rows):
    # pyins' linear error model leaves out the velocity terms of the position-error kinematics (its
    # F[DR, DR] is zero) and the change of the transport rate with the latitude error; at 250 m/s these
    # move its accelerometer-bias response by 3.4 % at the end of the hour. The reference for this
    # source is therefore pyins' own nonlinear strapdown integration of the same trajectory with the
    # bias added to each body axis in turn (compare_ins.nonlinear_bias_sigma, the covariance of a
    # random constant as the root-sum-square of the three responses): allanins agrees with it to
    # 3e-5, pyins' linear model does not, so the 3.4 % is theirs.
    east = [r for r in rows if r[0] == "east" and r[1] == "accel bias"]
    ref = compare_ins.nonlinear_bias_sigma([r[2] for r in east])
    for (_n, _s, t, ours, _theirs, _q), nl in zip(east, ref):
        assert abs(ours / nl - 1) < 0.03, (t, ours, nl)   # the requirement
        assert abs(ours / nl - 1) < 1e-3, (t, ours, nl)   # as measured: 3e-5 (second order in the bias)
    # and pyins' linear model is the one that drifts off in the last quarter hour (1.03 at 3540 s)
    t_last, theirs_last, nl_last = east[-1][2], east[-1][4], ref[-1]
    assert t_last > 3500 and theirs_last / nl_last > 1.02, (t_last, theirs_last, nl_last)


def test_local_level_matches_a_nonlinear_strapdown_integration():
    from pyins import sim, strapdown, transform

    dt = 0.1
    tr = allanins.NavigationTrajectory.rhumb_line(3600.0, 55.0, 37.0, 10000.0, 250.0, 90.0, dt_s=dt)
    t = np.asarray(tr.times)
    smp = [tr.nav_sample(x) for x in t]
    lla = np.column_stack([np.degrees([d["lat"] for d in smp]), np.degrees([d["lon"] for d in smp]),
                           np.full(len(t), 10000.0)])
    vel = np.array([d["v_n"] for d in smp])
    rph = np.tile([0.0, 0.0, 90.0], (len(t), 1))
    b = np.array([3.44e-3, -2e-3, 0.0])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        truth, imu = sim.generate_imu(t, lla, rph, vel, sensor_type="increment")
        inc = strapdown.compute_increments_from_imu(imu, "increment")
        inc[["dv_x", "dv_y", "dv_z"]] += b * dt
        nav = strapdown.Integrator(truth.iloc[0], with_altitude=False).integrate(inc)
        err = transform.compute_state_difference(nav, truth)
    ours = allanins.propagate(tr, allanins.SensorErrors(accel_bias=b), t_end=3600.0, dt=1.0, model="local_level",
                              vertical="held", mode="envelope")
    for T in (900.0, 1800.0, 2700.0, 3590.0):
        e = err.iloc[int(round(T / dt))][["north", "east"]].to_numpy(dtype=float)
        got = ours.at(T).dS[0, :2]
        assert np.linalg.norm(got - e) < 3e-3 * np.linalg.norm(e), (T, got, e)
