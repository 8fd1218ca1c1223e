"""gnss-ins-sim's IMU error dictionary, a Python snippet ``gnss_ins_sim_errors.py``.

Units and convention: engineering units, per axis; the white noise is a **continuous-time density**
(angle / velocity random walk), the bias drift a first-order Gauss-Markov process given by its
stationary standard deviation and correlation time:

| key | unit | written from |
|---|---|---|
| ``gyro_arw`` | deg/sqrt(h) | gyro N |
| ``gyro_b_stability`` | deg/h | gyro B, or the Gauss-Markov term's sigma |
| ``gyro_b_corr`` | s | the Gauss-Markov term's tau_c, or 100 s |
| ``accel_vrw`` | m/s/sqrt(h) | accel N |
| ``accel_b_stability`` | m/s^2 | accel B, or the Gauss-Markov term's sigma |
| ``accel_b_corr`` | s | as for the gyro |
| ``gyro_b``, ``accel_b`` | deg/h, m/s^2 | 0: a constant bias is not in an Allan fit |

Sources (repository https://github.com/Aceinna/gnss-ins-sim): ``README.md`` ("Manually define the
model": the keys and units above); ``gnss_ins_sim/sim/imu_model.py`` (``IMU.__init__`` converts
``gyro_arw`` with D2R/60 to rad/s/sqrt(Hz) and ``gyro_b_stability`` with D2R/3600 to rad/s,
``accel_vrw`` with 1/60); ``gnss_ins_sim/pathgen/pathgen.py`` (``gyro_gen`` / ``acc_gen`` draw the white
noise per sample as ``arw / sqrt(dt) * randn``: the arw is used as a density, whatever name the text
gives it; ``bias_drift`` runs ``b <- (1 - dt/tau) b + drift sqrt(1 - exp(-2 dt/tau)) w``, so ``drift``
is the stationary standard deviation).

Pitfalls found there: the README says ``b_corr = inf`` gives a random-walk bias, but ``bias_drift``
then draws white noise of standard deviation ``drift`` (no walk), so this file never writes inf; and
gnss-ins-sim has no rate-random-walk input, so K is written only in a comment.

Without a Gauss-Markov term in the fit, ``b_stability`` is the bias instability B and ``b_corr`` the
100 s of gnss-ins-sim's built-in IMU models (``imu_model.py``), marked as a default. Three channels of a
sensor give the three entries; another count gives the combined value (``combine``) on every axis.
Unresolved terms are their 95 % upper bounds, marked.
"""
from __future__ import annotations

from typing import Dict, List

from .. import units
from ._common import Values, header, num

__all__ = ["FILENAMES", "DEFAULT_CORRELATION_TIME", "render", "gnss_ins_sim_numbers"]

FILENAMES = ("gnss_ins_sim_errors.py",)

#: the correlation time of gnss-ins-sim's built-in IMU models (gnss_ins_sim/sim/imu_model.py), s
DEFAULT_CORRELATION_TIME = 100.0



def gnss_ins_sim_numbers(v: Values, sensor: str) -> Dict[str, object]:
    """The per-axis values of one sensor in gnss-ins-sim's units, and their notes."""
    N = v.get(sensor, "N")
    B = v.get(sensor, "B")
    K = v.get(sensor, "K")
    n_axes, n_ok = N.per_axis3()
    notes: List[str] = []
    if not n_ok:
        notes.append(f"{len(v.channels[sensor])} {sensor} channels: the combined value on all axes")
    if sensor == "gyro":
        white = [x / units.DEG_PER_SQRT_H for x in n_axes]    # rad/sqrt(s) -> deg/sqrt(h)
        to_b = 1.0 / units.DEG_PER_H                           # rad/s -> deg/h
    else:
        white = [x / units.M_PER_S_PER_SQRT_H for x in n_axes]  # m/s/sqrt(s) -> m/s/sqrt(h)
        to_b = 1.0
    gm_axes = v.gauss_markov_axes.get(sensor)
    if gm_axes is not None and all(p is not None for p in gm_axes) and len(gm_axes) == 3:
        stab = [p[0] * to_b for p in gm_axes]
        corr = [p[1] for p in gm_axes]
        stab_note = "the slowest Gauss-Markov term of the fit (stationary sigma, tau_c)"
        corr_default = False
    elif v.gauss_markov.get(sensor) is not None:
        sg, tc = v.gauss_markov[sensor]
        stab, corr = [sg * to_b] * 3, [tc] * 3
        stab_note = "the slowest Gauss-Markov term of the fit, combined over the axes"
        corr_default = False
    else:
        b_axes, _ = B.per_axis3()
        stab = [x * to_b for x in b_axes]
        corr = [DEFAULT_CORRELATION_TIME] * 3
        stab_note = "the bias instability B (no Gauss-Markov term in the fit)"
        corr_default = True
        if not B.all_resolved:
            notes.append(B.note("the bias instability B"))
    if not N.all_resolved:
        notes.append(N.note("the white noise N"))
    return {"white": white, "stability": stab, "corr": corr, "stability_note": stab_note,
            "corr_default": corr_default, "K": K, "notes": notes}


def _arr(vals) -> str:
    return "np.array([" + ", ".join(num(x) for x in vals) + "])"


def render(v: Values, **_ignored) -> Dict[str, str]:
    """{file name: text}; ValueError without both gyro and accel channels (gnss-ins-sim needs both)."""
    v.require("gnss-ins-sim's IMU error model", "gyro", "accel")
    lines = ['"""gnss-ins-sim IMU error dictionary, written by allanins (use: imu_model.IMU(accuracy=imu_err, ...)).', ""]
    lines += header(v, "gnss-ins-sim IMU errors", [
        "units as gnss-ins-sim's README: arw deg/sqrt(h) and vrw m/s/sqrt(h) (continuous densities),",
        "b_stability deg/h and m/s^2 (stationary sigma of the Gauss-Markov drift), b_corr s, per axis",
        "gnss-ins-sim has no rate random walk input: K is given in comments only"], prefix="")
    lines += ['"""', "import numpy as np", "", "imu_err = {"]
    for sensor in ("gyro", "accel"):
        x = gnss_ins_sim_numbers(v, sensor)
        wk, wu = ("gyro_arw", "deg/sqrt(h)") if sensor == "gyro" else ("accel_vrw", "m/s/sqrt(h)")
        bu = "deg/h" if sensor == "gyro" else "m/s^2"
        for note in x["notes"]:
            lines.append(f"    # {sensor}: {note}")
        lines.append(f"    '{sensor}_b': np.array([0.0, 0.0, 0.0]),  # [{bu}] constant bias: not in an Allan fit")
        lines.append(f"    '{wk}': {_arr(x['white'])},  # [{wu}] from N (continuous density)")
        lines.append(f"    '{sensor}_b_stability': {_arr(x['stability'])},  # [{bu}] {x['stability_note']}")
        lines.append(f"    '{sensor}_b_corr': {_arr(x['corr'])},  # [s] "
                     + ("DEFAULT: gnss-ins-sim's built-in models' 100 s, not from the fit"
                        if x["corr_default"] else "from the fit"))
        K = x["K"]
        ku = "rad/s/sqrt(s)" if sensor == "gyro" else "m/s^2/sqrt(s)"
        knote = K.note("the random walk K")
        lines.append(f"    # {sensor} rate random walk K (no gnss-ins-sim input): "
                     + ", ".join(f"{k:.6g}" for k in K.axes) + f" [{ku}]" + (f" {knote}" if knote else ""))
    lines.append("}")
    return {FILENAMES[0]: "\n".join(lines) + "\n"}
