"""Gauss-Markov biases in the batch covariance mode (allanins.propagate(..., gauss_markov=...)):
the closed form of a level, non-rotating article model, equality with the step-wise propagator on
the local-level model, and the refusals."""
import math

import numpy as np
import pytest

import allanins as ai


def test_batch_covariance_has_the_gauss_markov_closed_form():
    # dV_x = -int b, b Gauss-Markov (sigma, T) from its stationary distribution:
    # Var dV_x = 2 sigma^2 T^2 (t / T - 1 + exp(-t / T)); T << dt, T ~ dt and T >> dt.
    traj = ai.LevelFlightTrajectory(100.0)
    sigma = 3e-3
    for T in (1e-3, 0.01, 50.0):
        r = ai.propagate(traj, ai.SensorErrors(), t_end=100.0, dt=0.01, mode="covariance", stride=1000,
                         gauss_markov={"accel_sigma": [sigma, 0, 0], "accel_tau": [T, 1, 1]})
        t = r.t[1:]
        want = 2 * sigma**2 * T**2 * (t / T - 1 + np.exp(-t / T))
        np.testing.assert_allclose(r.dV[1:, 0] ** 2, want, rtol=1e-9)
        assert np.all(r.dS[:, 2] == 0)


def test_batch_covariance_equals_the_stepwise_propagator_local_level():
    traj = ai.NavigationTrajectory.stationary(1800.0, 55.0, 37.0, 100.0)
    gm = {"accel_sigma": [1e-2, 2e-3, 5e-3], "accel_tau": [1e-3, 0.5, 300.0],
          "gyro_sigma": 1e-5, "gyro_tau": [200.0, 1e-3, 0.2]}
    r = ai.propagate(traj, ai.SensorErrors(), t_end=1800.0, dt=1.0, mode="covariance", stride=60,
                     model="local_level", vertical="baro", gauss_markov=gm)
    p = ai.propagator(ai.SensorErrors(), model="local_level", vertical="baro", gauss_markov=gm)
    for k in range(1800):
        p.step_on(traj, float(k), 1.0)
    np.testing.assert_allclose(r.x[-1], p.sigma, rtol=1e-5)
    np.testing.assert_allclose(r.P_end, p.covariance, rtol=1e-5, atol=1e-5 * np.abs(p.covariance).max())


def test_gauss_markov_refusals():
    traj = ai.LevelFlightTrajectory(100.0)
    with pytest.raises(ValueError, match="covariance mode only"):
        ai.propagate(traj, ai.SensorErrors(), t_end=10.0, mode="envelope", gauss_markov={"accel_sigma": 1e-3})
    with pytest.raises(ValueError, match="accel_tau"):
        ai.propagate(traj, ai.SensorErrors(), t_end=10.0, mode="covariance",
                     gauss_markov={"accel_sigma": 1e-3, "accel_tau": 0.0})
    with pytest.raises(ValueError, match="unknown key"):
        ai.propagate(traj, ai.SensorErrors(), t_end=10.0, mode="covariance", gauss_markov={"sigma": 1e-3})
    # zero sigmas: no Gauss-Markov bias, the envelope runs
    r = ai.propagate(traj, ai.SensorErrors(), t_end=10.0, mode="envelope", gauss_markov={"accel_tau": 5.0})
    assert np.all(r.x == 0) and math.isclose(r.t[-1], 10.0)


def test_budget_of_a_gauss_markov_propagation_is_refused():
    r = ai.propagate(ai.LevelFlightTrajectory(100.0), ai.SensorErrors(), t_end=10.0, mode="covariance",
                     gauss_markov={"gyro_sigma": 1e-5, "gyro_tau": 2.0})
    assert r.gauss_markov is not None
    with pytest.raises(ValueError, match="Gauss-Markov"):
        r.budget()
