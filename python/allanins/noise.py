"""Noise coefficients Q, N, B, K, R of an Allan-deviation curve (``include/allanins/noise_fit.hpp``).

Two readings of the same curve::

    r = allanins.oadev(imu, rate=100.0)            # carries .edf (confidence intervals)
    fit = allanins.fit_noise(r, unit=["m/s^2"] * 3 + ["rad/s"] * 3)
    fit.N, fit.sigma.N, fit.resolved.B             # one value per channel, SI
    print(fit.table())                             # engineering units (deg/sqrt(h), m/s/sqrt(h), ...)
    slopes = allanins.read_slopes(r, unit=...)     # the article's / MATLAB's reading of the slopes

``fit_noise`` is a weighted non-negative least-squares fit of
sigma^2 = 3 Q^2/tau^2 + N^2/tau + B^2 (2 ln 2/pi) + K^2 tau/3 + R^2 tau^2/2, weighted by the EDF of each
point. A coefficient the data do not resolve (its square not above twice its standard deviation) is
reported as a one-sided 95 % upper bound, with ``resolved`` False. ``read_slopes`` reads B from the
minimum (sigma_min / 0.6643), N on the -1/2 line at 1 s, K on the +1/2 line at 3 s, Q on the -1 line,
R on the +1 line; where the curve never has the slope, the value is an upper bound (resolved False).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Optional, Sequence, Union

import numpy as np

from . import _core
from .allan import AllanResult
from .units import TERMS, data_unit, engineering_unit

__all__ = ["NoiseCoefficients", "Terms", "fit_noise", "read_slopes"]


@dataclass(frozen=True)
class Terms:
    """One array per term, each of shape (C,) (one value per channel)."""

    Q: np.ndarray
    N: np.ndarray
    B: np.ndarray
    K: np.ndarray
    R: np.ndarray

    def __getitem__(self, term: str) -> np.ndarray:
        if term not in TERMS:
            raise KeyError(term)
        return getattr(self, term)

    @classmethod
    def _from(cls, mat: np.ndarray) -> "Terms":
        return cls(*(np.array(mat[:, j]) for j in range(5)))


@dataclass
class NoiseCoefficients:
    """Coefficients per channel, SI (rad, rad/sqrt(s), rad/s, ... for gyros; m/s, m/s/sqrt(s), m/s^2, ...).

    Attributes
    ----------
    Q, N, B, K, R : ndarray, shape (C,)
        The estimate, or the upper bound where ``resolved`` is False.
    sigma : Terms
        1-sigma uncertainties (for an unresolved fitted term: the square root of the standard deviation
        of its squared coefficient).
    resolved : Terms
        Booleans per channel: whether the data determine the term.
    method : str
        ``"fit"`` or ``"read_slopes"``.
    sensors : tuple of str or None
        ``"gyro"`` / ``"accel"`` per channel (None: unknown, tables print SI).
    """

    method: str
    value: np.ndarray
    sigma_matrix: np.ndarray
    resolved_matrix: np.ndarray
    sensors: tuple
    squared: Optional[np.ndarray] = None
    squared_sd: Optional[np.ndarray] = None
    extra: dict = field(default_factory=dict, repr=False)

    Q = property(lambda self: self.value[:, 0])
    N = property(lambda self: self.value[:, 1])
    B = property(lambda self: self.value[:, 2])
    K = property(lambda self: self.value[:, 3])
    R = property(lambda self: self.value[:, 4])

    @property
    def sigma(self) -> Terms:
        return Terms._from(self.sigma_matrix)

    @property
    def resolved(self) -> Terms:
        return Terms._from(self.resolved_matrix)

    def __getitem__(self, term: str) -> np.ndarray:
        if term not in TERMS:
            raise KeyError(term)
        return getattr(self, term)

    def in_engineering_units(self, term: str) -> tuple[np.ndarray, np.ndarray, list]:
        """(values, sigmas, unit names) of one term in the engineering units of each channel's sensor."""
        j = TERMS.index(term)
        vals, sds, names = [], [], []
        for c, s in enumerate(self.sensors):
            if s is None:
                f, name = 1.0, "SI"
            else:
                name, _si, f = engineering_unit(s, term)
            vals.append(self.value[c, j] / f)
            sds.append(self.sigma_matrix[c, j] / f)
            names.append(name)
        return np.array(vals), np.array(sds), names

    def table(self, channels: Optional[Sequence[str]] = None, digits: int = 4) -> str:
        """The coefficients as a text table in engineering units (gyro: arcsec, deg/sqrt(h), deg/h,
        deg/h/sqrt(h), deg/h^2; accel: m/s, m/s/sqrt(h), m/s^2, m/s^2/sqrt(h), m/s^2/h). An unresolved
        term prints as ``< bound``; a resolved one as ``value +- sigma``."""
        C = self.value.shape[0]
        names = list(channels) if channels is not None else [f"ch{c}" for c in range(C)]
        if len(names) != C:
            raise ValueError(f"{len(names)} channel names for {C} channels")
        head = "fit_noise (weighted NNLS)" if self.method == "fit" else "read_slopes (the article's reading)"
        lines = [f"{head}: value +- 1 sigma; '<' marks a bound on a term the data do not resolve "
                 f"({'one-sided 95 %' if self.method == 'fit' else 'smallest value the curve allows'})"]
        rows = []
        for c in range(C):
            sensor = self.sensors[c]
            cells = [names[c], sensor or "-"]
            for j, t in enumerate(TERMS):
                if sensor is None:
                    f, unit = 1.0, "SI"
                else:
                    unit, _si, f = engineering_unit(sensor, t)
                v, s = self.value[c, j] / f, self.sigma_matrix[c, j] / f
                txt = f"{v:.{digits}g} +- {s:.2g}" if self.resolved_matrix[c, j] else f"< {v:.{digits}g}"
                cells.append(f"{txt} {unit}")
            rows.append(cells)
        header = ["channel", "sensor"] + list(TERMS)
        widths = [max(len(header[i]), *(len(r[i]) for r in rows)) for i in range(len(header))]
        lines.append("  ".join(h.ljust(w) for h, w in zip(header, widths)))
        for r in rows:
            lines.append("  ".join(x.ljust(w) for x, w in zip(r, widths)))
        return "\n".join(lines)

    def __str__(self) -> str:
        return self.table()


def _channels(result: AllanResult) -> int:
    return 1 if np.ndim(result.dev) == 1 else int(np.shape(result.dev)[1])


def _sensors_and_scale(result: AllanResult, sensors, unit) -> tuple[tuple, np.ndarray]:
    C = _channels(result)

    def per_channel(x, what):
        if x is None or isinstance(x, str):
            return [x] * C
        x = list(x)
        if len(x) != C:
            raise ValueError(f"{what} has {len(x)} entries for {C} channels")
        return x

    units, sens = per_channel(unit, "unit"), per_channel(sensors, "sensors")
    scale = np.ones(C)
    out = []
    for c in range(C):
        s = sens[c]
        if units[c] is not None:
            su, scale[c] = data_unit(units[c])
            if s is not None and s != su:
                raise ValueError(f"channel {c}: unit {units[c]!r} is a {su} unit, but sensors says {s!r}")
            s = su
        if s is not None and s not in ("gyro", "accel"):
            raise ValueError(f"sensors must be 'gyro' or 'accel' (or None), got {s!r}")
        out.append(s)
    return tuple(out), scale


def _prepare(result: AllanResult):
    if not isinstance(result, AllanResult):
        raise TypeError(f"expected an AllanResult, got {type(result).__name__}")
    if result.statistic not in ("oadev", "adev"):
        raise ValueError(f"the noise model is that of the Allan variance: give an oadev or adev result, "
                         f"got {result.statistic}")
    if result.edf is None:
        raise ValueError("the result carries no EDF: compute it with confidence= (the default) set")
    dev = np.asarray(result.dev, dtype=float).reshape(len(result.taus), -1)
    edf = np.asarray(result.edf, dtype=float).reshape(len(result.taus), -1)
    alpha = np.asarray(result.alpha if result.alpha is not None else np.zeros((0, 0)), dtype=np.int32)
    alpha = alpha.reshape(len(result.taus), -1) if alpha.size else np.zeros((0, 0), dtype=np.int32)
    return dev, edf, alpha


def _finish(method, raw, sensors, scale) -> NoiseCoefficients:
    value, sigma, resolved, sq, sqsd = (np.array(a) for a in raw)
    s = scale[:, None]
    return NoiseCoefficients(method=method, value=value * s, sigma_matrix=sigma * s,
                             resolved_matrix=resolved.astype(bool), sensors=sensors, squared=sq * s * s,
                             squared_sd=sqsd * s * s)


def fit_noise(result: AllanResult, *, sensors: Union[str, Sequence[Optional[str]], None] = None,
              unit: Union[str, Sequence[Optional[str]], None] = None, tau_min: float = 0.0,
              tau_max: float = np.inf) -> NoiseCoefficients:
    """Weighted non-negative least-squares fit of the five-term Allan model.

    Parameters
    ----------
    result : AllanResult
        An ``oadev`` (preferably on the default octave grid) or ``adev`` result with intervals
        (``confidence`` not None): the EDF of each point sets its weight.
    sensors : "gyro", "accel", or one per channel, optional
        What each channel is; used by :meth:`NoiseCoefficients.table` for the engineering units.
    unit : str or one per channel, optional
        Unit of the data the result was computed from (a key of ``allanins.units.DATA_UNITS``: "rad/s",
        "deg/s", "deg/h", "m/s^2", "g", "mg", or for increments "rad", "deg", "m/s"). The coefficients
        are converted to SI with it, and it implies the sensor. Default: the data were SI.
    tau_min, tau_max : float
        Only points with tau_min <= tau <= tau_max (s) are fitted.

    Returns
    -------
    NoiseCoefficients
        ``.Q .N .B .K .R`` (SI, one per channel: the estimate, or the 95 % upper bound where
        ``.resolved`` is False), ``.sigma`` (1-sigma), ``.resolved``, ``.table()``.

    Raises
    ------
    ValueError
        Another statistic than oadev / adev, a result without EDF, an unknown unit, a channel with no
        point in the tau range.
    """
    dev, edf, alpha = _prepare(result)
    sens, scale = _sensors_and_scale(result, sensors, unit)
    raw = _core.fit_noise(result.statistic, result.m.tolist(), 1.0 / result.rate, int(result.n_phase), dev, edf,
                          alpha, float(tau_min), float(tau_max))
    return _finish("fit", raw, sens, scale)


def read_slopes(result: AllanResult, *, sensors: Union[str, Sequence[Optional[str]], None] = None,
                unit: Union[str, Sequence[Optional[str]], None] = None, min_edf: float = 5.0) -> NoiseCoefficients:
    """The article's (and MATLAB's allanvar example's) reading of the curve.

    B = sigma_min / 0.6643; N on the -1/2 line at tau = 1 s, K on the +1/2 line at 3 s, Q on the -1
    line (Q = sigma tau / sqrt 3), R on the +1 line (R = sigma sqrt 2 / tau); each line is drawn through
    the points whose local slope is within 0.1 of its slope. A term whose slope never appears is an
    upper bound (``resolved`` False); B is resolved only at an interior minimum. Only points with at
    least ``min_edf`` equivalent degrees of freedom are read (0 reads every point: the plain article
    rule, which takes the scatter of the last points for slopes and minima). Other parameters as
    :func:`fit_noise`.
    """
    dev, edf, _alpha = _prepare(result)
    sens, scale = _sensors_and_scale(result, sensors, unit)
    raw = _core.read_slopes(result.statistic, result.m.tolist(), 1.0 / result.rate, int(result.n_phase), dev, edf,
                            float(min_edf))
    return _finish("read_slopes", raw, sens, scale)
