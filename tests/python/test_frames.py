"""One frame and one sign for SensorErrors (docs/conventions.md, "Sensor errors: one frame, one sign"):
the sensor axes forward, right, down with sensor output = truth + error, for both error models. The
same physical IMU gives the same early-time errors in the article's flat model and in the local-level
model, compared in NED (article x = north, z = east, y = up = -down)."""
import math

import numpy as np
import pytest

import allanins

W_IE = 7.292115e-5  # rad/s, WGS-84


def somigliana(lat_deg):
    """WGS-84 normal gravity on the ellipsoid (NIMA TR8350.2 eq. 4-1), written out here."""
    a, f, ge, gp = 6378137.0, 1 / 298.257223563, 9.7803253359, 9.8321849378
    e2, b = f * (2 - f), a * (1 - f)
    k, s2 = b * gp / (a * ge) - 1, math.sin(math.radians(lat_deg)) ** 2
    return ge * (1 + k * s2) / math.sqrt(1 - e2 * s2)


def ned(v):
    """Article geographic (x north, y up, z east) -> north, east, down."""
    return np.array([v[0], v[2], -v[1]])


def the_imu():
    """A signed bias on every accelerometer and gyro axis, an accelerometer misalignment (the forward
    accelerometer senses 2e-4 of the down input) and scale factor (the down one over-reads by 5e-4): on
    a vehicle at rest the accelerometers sense g, the gyros only the Earth rate, which the article's
    level flight does not have."""
    sf = np.zeros((3, 3))
    sf[2, 2] = 5e-4
    mis = np.zeros((3, 3))
    mis[0, 2] = 2e-4
    return allanins.SensorErrors(accel_bias=[1e-3, -2e-3, 1.5e-3], gyro_bias=[1e-5, -2e-5, 3e-5],
                                 accel_scale_factor=sf, accel_misalignment=mis)


def test_the_same_imu_gives_the_same_early_errors_in_both_models():
    # Level, at rest, heading north at 45 deg; the article model with the same gravity. The flat model
    # lacks the Earth rate (-w_ie x psi, -2 w_ie x dV: over t they move w_ie t of a block into the
    # others) and the Schuler and gravity-gradient feedback (psi_E' = dV_N / R, dV_D' = 2 g / R dS_D:
    # b t^2 / 2 becomes b / w_s^2 (1 - cos w_s t), a relative change of w_s^2 t^2 / 12 and less), so each
    # block agrees to w_ie t + w_s^2 t^2 / 2 of its size: 8.1e-4 at 10 s, 7.2e-3 at 60 s (the differences
    # are 5.1e-4 and 2.6e-3; a wrong sign or axis differs by order 1).
    lat, t_end = 45.0, 60.0
    g = somigliana(lat)
    s = the_imu()
    flat = allanins.LevelFlightTrajectory(0.0, 0.0, g)
    earth = allanins.NavigationTrajectory.stationary(t_end, lat, 0.0, 0.0, 0.0)
    pa = allanins.propagate(flat, s, t_end=t_end, dt=0.01, mode="envelope")
    pl = allanins.propagate(earth, s, t_end=t_end, dt=0.01, model="local_level", mode="envelope")
    ws2 = g / 6.37e6
    for t in (10.0, 60.0):
        xa, xl = pa.at([t]), pl.at([t])
        rel = W_IE * t + ws2 * t * t / 2
        for block in ("dV", "dS", "dalpha"):
            a, ll = ned(getattr(xa, block)[0]), getattr(xl, block)[0]
            assert np.linalg.norm(a) > 0
            assert np.linalg.norm(a - ll) < rel * np.linalg.norm(a), (t, block, a, ll)


@pytest.mark.parametrize("model", ["article", "local_level"])
def test_a_positive_forward_accelerometer_bias_gives_plus_b_t_north(model):
    b, t = 1e-3, 10.0
    s = allanins.SensorErrors(accel_bias=[b, 0, 0])
    if model == "article":
        tr = allanins.LevelFlightTrajectory(0.0)
        r = allanins.propagate(tr, s, t_end=t, dt=0.01, mode="envelope")
    else:
        tr = allanins.NavigationTrajectory.stationary(t, 45.0, 0.0, 0.0, 0.0)
        r = allanins.propagate(tr, s, t_end=t, dt=0.01, model=model, mode="envelope")
    assert r.at([t]).dV[0, 0] == pytest.approx(b * t, rel=1e-3)
    assert r.at([t]).dS[0, 0] == pytest.approx(b * t * t / 2, rel=1e-3)


def test_the_article_scenario_sensor_is_its_table_on_the_frd_axes():
    from allanins.study.article import PAPER_ACCEL_BI_M_PER_S2, PAPER_ARW_DEG_PER_SQRT_H, paper_sensor_si

    _, sensor = allanins.paper_scenario()
    fields = paper_sensor_si()
    # forward, right, down = the article's x, z (starboard), y (up)
    np.testing.assert_array_equal(fields["accel_bias_instability"], np.array(PAPER_ACCEL_BI_M_PER_S2)[[0, 2, 1]])
    np.testing.assert_allclose(sensor.gyro_arw, np.array(PAPER_ARW_DEG_PER_SQRT_H)[[0, 2, 1]] * math.pi / 180 / 60,
                               rtol=1e-15)
    np.testing.assert_array_equal(fields["accel_scale_factor"], sensor.accel_scale_factor)
    np.testing.assert_array_equal(sensor.accel_scale_factor, -1e-3 * np.eye(3))
