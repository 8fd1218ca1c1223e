"""Kalibr's IMU noise file (``imu.yaml``) from fitted noise coefficients.

Kalibr (and OpenVINS, VINS-Fusion, ORB-SLAM3, which read the same numbers) model each axis as white
noise plus a random-walk bias and take one value per sensor:

| Kalibr key | allanins term | unit |
|---|---|---|
| ``gyroscope_noise_density`` | gyro N (ARW) | rad/s/sqrt(Hz) (= rad/sqrt(s)) |
| ``gyroscope_random_walk`` | gyro K (rate random walk) | rad/s^2/sqrt(Hz) |
| ``accelerometer_noise_density`` | accel N (VRW) | m/s^2/sqrt(Hz) (= m/s/sqrt(s)) |
| ``accelerometer_random_walk`` | accel K | m/s^3/sqrt(Hz) |

These are continuous-time densities: N and K in SI are already in Kalibr's units (no sqrt(rate)
factor; Kalibr applies it itself). Of the three axes the largest value is written (the conservative
choice for a filter's process noise). A random walk the record does not resolve is written as its
upper bound, and the file says so; Kalibr's own documentation advises inflating the values for
vibration and temperature, which this file does not do.
"""
from __future__ import annotations

from typing import Optional, Sequence

import numpy as np

__all__ = ["kalibr_values", "kalibr_yaml"]


def kalibr_values(noise, sensors: Sequence[str]) -> dict:
    """The four Kalibr numbers (SI) and, for each, whether every axis resolved the term.

    Parameters
    ----------
    noise : NoiseCoefficients
        SI coefficients per channel (``allanins.fit_noise``).
    sensors : sequence of "gyro" / "accel", one per channel
    """
    out = {}
    sensors = list(sensors)
    for sensor, prefix in (("gyro", "gyroscope"), ("accel", "accelerometer")):
        idx = [i for i, s in enumerate(sensors) if s == sensor]
        if not idx:
            continue
        for term, key in (("N", "noise_density"), ("K", "random_walk")):
            vals = np.asarray(noise[term], dtype=float)[idx]
            res = np.asarray(noise.resolved[term], dtype=bool)[idx]
            out[f"{prefix}_{key}"] = {"value": float(np.max(vals)), "resolved": bool(res.all()),
                                      "per_axis": [float(v) for v in vals]}
    return out


def kalibr_yaml(noise, sensors: Sequence[str], rate: float, topic: Optional[str] = None,
                source: str = "") -> str:
    """The text of a Kalibr ``imu.yaml`` (written by hand: no YAML library needed).

    Parameters
    ----------
    noise : NoiseCoefficients
    sensors : one of "gyro" / "accel" per channel
    rate : float
        ``update_rate``, Hz.
    topic : str, optional
        ``rostopic`` (default ``/imu0``).
    source : str
        What the numbers come from, for the header comment.
    """
    vals = kalibr_values(noise, sensors)
    lines = ["# Kalibr IMU noise model, written by allanins from an Allan-deviation fit.",
             f"# source: {source}" if source else "# source: (not given)",
             "# Continuous-time densities, the largest of the three axes; Kalibr recommends inflating them"
             " for vibration and temperature."]
    for key, unit in (("accelerometer_noise_density", "m/s^2/sqrt(Hz)"),
                      ("accelerometer_random_walk", "m/s^3/sqrt(Hz)"),
                      ("gyroscope_noise_density", "rad/s/sqrt(Hz)"),
                      ("gyroscope_random_walk", "rad/s^2/sqrt(Hz)")):
        if key not in vals:
            lines.append(f"# {key}: no {key.split('_')[0]} channel in the record")
            continue
        v = vals[key]
        note = "" if v["resolved"] else "  # upper bound: the record does not resolve this term"
        axes = ", ".join(f"{x:.6g}" for x in v["per_axis"])
        lines.append(f"{key}: {v['value']:.6e}  # [{unit}] axes: {axes}{note}")
    lines.append(f"update_rate: {float(rate):.6g}  # [Hz]")
    lines.append(f"rostopic: {topic or '/imu0'}")
    return "\n".join(lines) + "\n"
