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

import math
from dataclasses import dataclass
from typing import Optional, Sequence, Union

import numpy as np

from . import _core
from .allan import AllanResult
from .units import TERMS, data_unit, engineering_unit

__all__ = ["NoiseCoefficients", "Terms", "FitQuality", "fit_noise", "read_slopes"]


# the goodness of fit is the core's FitQuality (tau_lo, tau_hi, points, excluded_short, model_error,
# chi2_dof, worst_rel, worst_tau, worst_sigma, floor_tau, adequate, and verdict() in words)
FitQuality = _core.FitQuality


@dataclass(frozen=True)
class Terms:
    """One array per term, each of shape (C,) (one value per channel).

    Attributes
    ----------
    Q, N, B, K, R : ndarray, shape (C,)
        The term's value on each channel; ``terms["N"]`` reads one by name.

    Examples
    --------
    A fit's ``sigma`` and ``resolved`` are Terms. White rate noise of 1-sigma s at rate f has
    N = s / sqrt(f): 0.01 / sqrt(100) = 1e-3, which the fit finds within a few sigma.

    >>> x = np.random.default_rng(1).standard_normal(10000) * 0.01
    >>> fit = allanins.fit_noise(allanins.oadev(x, rate=100.0))
    >>> resolved = fit.resolved
    >>> resolved["N"] is resolved.N, resolved.N.tolist(), resolved.B.tolist()
    (True, [True], [False])
    >>> bool(abs(fit.N[0] - 1e-3) < 3 * fit.sigma["N"][0])
    True
    """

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
        return cls(*(np.asarray(mat[:, j]) for j in range(5)))


def _model(m) -> "_core.NoiseModel":
    """A channel's model: the core's NoiseModel, or one made of a dict {"power": [Q^2, .., R^2],
    "components": [{"kind", "weight", "shape", ...}, ...]}."""
    if isinstance(m, _core.NoiseModel):
        return m
    if not isinstance(m, dict) or "power" not in m:
        raise TypeError(f"a model must be a NoiseModel or a dict with 'power' and 'components', got {type(m).__name__}")
    return _core.NoiseModel(power=[float(p) for p in m["power"]],
                            components=[c if isinstance(c, _core.NoiseComponent) else _core.NoiseComponent(**c)
                                        for c in m.get("components", [])])


class NoiseCoefficients(_core.NoiseCoefficients):
    """Coefficients per channel, SI (rad, rad/sqrt(s), rad/s, ... for gyros; m/s, m/s/sqrt(s), m/s^2, ...):
    the compiled core's result (its models and goodness of fit stay C++ objects), with the reading by term,
    the sensors of the channels and the tables in engineering units added.

    Parameters
    ----------
    method : str
        Where the values come from: ``"fit"`` (as :func:`fit_noise`), ``"read_slopes"``, or a user's own
        source (``"file"``, ...).
    value : array_like, shape (C, 5)
        Q, N, B, K, R per channel, SI: the estimate, or the upper bound where not resolved.
    sigma_matrix : array_like, shape (C, 5), optional
        Their 1-sigma (default 0).
    resolved_matrix : array_like of bool, shape (C, 5)
        Whether the data determine each term.
    sensors : sequence of {"gyro", "accel", None}, optional
        What each channel is (None: unknown, tables print SI).
    models : sequence of NoiseModel or dict, optional
        The model behind each channel's values (``_core.NoiseModel(power=[Q^2, .., R^2], components=[...])``;
        a dict ``{"power": ..., "components": [{"kind", "weight", "shape"}, ...]}`` is taken as one).

    Attributes
    ----------
    Q, N, B, K, R : ndarray, shape (C,)
        The estimate, or the upper bound where ``resolved`` is False.
    sigma : Terms
        1-sigma uncertainties (for an unresolved fitted term: the square root of the standard deviation
        of its squared coefficient); ``sigma_matrix`` is the same as a (C, 5) array.
    resolved : Terms
        Booleans per channel: whether the data determine the term; ``resolved_matrix`` as (C, 5).
    value, squared, squared_sd : ndarray, shape (C, 5)
        The coefficients, and (fit only) the power-law weights and their standard deviations.
    models : list of NoiseModel
        Per channel, the model behind the values (its ``power`` weights and ``components``).
    quality : list of FitQuality
        Per channel, ``fit_noise`` only: how well the model explains the curve (``.verdict()``).
    method : str
        ``"fit"`` or ``"read_slopes"``.
    sensors : tuple of str or None
        ``"gyro"`` / ``"accel"`` per channel.

    Raises
    ------
    ValueError
        Values of the wrong shape, negative or not finite; sensors of another length than the channels.

    Examples
    --------
    >>> import numpy as np
    >>> c = NoiseCoefficients("file", [[0.0, 1e-4, 2e-5, 0.0, 0.0]], resolved_matrix=np.ones((1, 5), bool),
    ...                       sensors=["gyro"])
    >>> c.N.tolist(), c.resolved.B.tolist(), c.sensors
    ([0.0001], [True], ('gyro',))
    """

    def __init__(self, method: str, value, sigma_matrix=None, resolved_matrix=None,
                 sensors: Optional[Sequence[Optional[str]]] = None, *, models: Optional[Sequence] = None) -> None:
        value = np.atleast_2d(np.asarray(value, dtype=float))
        if resolved_matrix is None:
            raise TypeError("NoiseCoefficients needs resolved_matrix: whether the data determine each term")
        super().__init__(value=value, resolved=np.atleast_2d(np.asarray(resolved_matrix, dtype=bool)),
                         sigma=None if sigma_matrix is None else np.atleast_2d(np.asarray(sigma_matrix, dtype=float)),
                         models=[_model(m) for m in (models or [])], fitted=method == "fit")
        self._describe_channels(method, sensors)

    @classmethod
    def _of(cls, core: "_core.NoiseCoefficients", scale: np.ndarray, sensors: tuple) -> "NoiseCoefficients":
        """This class around a result of the core (copied), each channel c in ``scale[c]`` times its unit."""
        out = cls.__new__(cls)
        _core.NoiseCoefficients.__init__(out, core, scale)
        out._describe_channels("fit" if core.fitted else "read_slopes", sensors)
        return out

    def _describe_channels(self, method: str, sensors) -> None:
        C = int(self.channels)
        self.sensors: tuple = tuple(sensors) if sensors is not None else (None,) * C
        if len(self.sensors) != C:
            raise ValueError(f"sensors has {len(self.sensors)} entries for {C} channels")
        self.method: str = str(method)

    Q = property(lambda self: self.value[:, 0], doc="quantization noise per channel (C,), SI")
    N = property(lambda self: self.value[:, 1], doc="white rate noise per channel (C,), SI")
    B = property(lambda self: self.value[:, 2], doc="bias instability per channel (C,), SI")
    K = property(lambda self: self.value[:, 3], doc="rate random walk per channel (C,), SI")
    R = property(lambda self: self.value[:, 4], doc="rate ramp per channel (C,), SI")
    sigma_matrix = property(lambda self: _core.NoiseCoefficients.sigma.__get__(self), doc="1-sigma (C, 5)")
    resolved_matrix = property(lambda self: _core.NoiseCoefficients.resolved.__get__(self), doc="resolved (C, 5)")

    @property
    def sigma(self) -> Terms:  # type: ignore[override]
        """1-sigma uncertainties by term."""
        return Terms._from(self.sigma_matrix)

    @property
    def resolved(self) -> Terms:  # type: ignore[override]
        """Whether the data determine each term, by term."""
        return Terms._from(self.resolved_matrix)

    @property
    def gauss_markov(self) -> list:
        """Per channel, the fitted first-order Gauss-Markov processes as (sigma, tau_c) tuples: stationary
        standard deviation in the SI unit of the rate (rad/s, m/s^2) and correlation time in s."""
        return [[(float(np.sqrt(c.weight)), float(c.shape)) for c in m.components if c.kind == "gauss_markov"]
                for m in self.models]

    @property
    def sinusoids(self) -> list:
        """Per channel, the fitted sinusoids as (amplitude, frequency) tuples: SI unit of the rate, Hz."""
        return [[(float(np.sqrt(c.weight)), float(c.shape)) for c in m.components if c.kind == "sinusoid"]
                for m in self.models]

    def adev(self, taus) -> np.ndarray:
        """The model's Allan deviation, in the SI unit of the rate.

        For ``fit_noise`` this is the fitted composite model (power-law terms, Gauss-Markov processes,
        sinusoids); for ``read_slopes``, the resolved terms of the reading.

        Parameters
        ----------
        taus : float or array_like, shape (T,)
            Averaging times, s.

        Returns
        -------
        ndarray, shape (T, C)

        Raises
        ------
        ValueError
            taus not one-dimensional or not positive; coefficients that carry no model (a user's own).

        Examples
        --------
        >>> import numpy as np, allanins
        >>> y = np.random.default_rng(0).standard_normal(100_000) * 1e-3
        >>> fit = allanins.fit_noise(allanins.oadev(y, rate=100.0, data_type="rate"))
        >>> bool(abs(fit.adev([1.0])[0, 0] / 1e-4 - 1) < 0.05)   # white noise: N / sqrt(tau)
        True
        """
        t = np.atleast_1d(np.asarray(taus, dtype=float))
        if t.ndim != 1:
            raise ValueError(f"taus must be one-dimensional, got shape {np.shape(taus)}")
        return super().adev(t)

    def __getitem__(self, term: str) -> np.ndarray:
        if term not in TERMS:
            raise KeyError(term)
        return getattr(self, term)

    def in_engineering_units(self, term: str) -> tuple[np.ndarray, np.ndarray, list]:
        """One term in the engineering units of each channel's sensor.

        Parameters
        ----------
        term : {"Q", "N", "B", "K", "R"}

        Returns
        -------
        (ndarray, ndarray, list of str)
            Values, sigmas and unit names per channel ("SI" where the sensor is unknown).

        Raises
        ------
        ValueError
            An unknown term.

        Examples
        --------
        >>> import numpy as np
        >>> c = NoiseCoefficients("file", [[0.0, np.radians(0.1) / 60, 0.0, 0.0, 0.0]],
        ...                       resolved_matrix=np.ones((1, 5), bool), sensors=["gyro"])
        >>> v, s, u = c.in_engineering_units("N")
        >>> round(float(v[0]), 6), u
        (0.1, ['deg/sqrt(h)'])
        """
        if term not in TERMS:
            raise ValueError(f"term must be one of {', '.join(TERMS)}, got {term!r}")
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
        """The coefficients as a text table in engineering units.

        Gyro: arcsec, deg/sqrt(h), deg/h, deg/h/sqrt(h), deg/h^2; accel: m/s, m/s/sqrt(h), m/s^2,
        m/s^2/sqrt(h), m/s^2/h. An unresolved term prints as ``< bound``; a resolved one as
        ``value +- sigma``; a fit adds each channel's verdict and components.

        Parameters
        ----------
        channels : sequence of str, optional
            One name per channel (default ch0, ch1, ...).
        digits : int
            Significant digits of the values.

        Returns
        -------
        str

        Raises
        ------
        ValueError
            Another number of names than channels.

        Examples
        --------
        >>> import numpy as np
        >>> c = NoiseCoefficients("file", [[0.0, np.radians(0.1) / 60, 0.0, 0.0, 0.0]],
        ...                       resolved_matrix=[[False, True, False, False, False]], sensors=["gyro"])
        >>> "0.1 +- 0 deg/sqrt(h)" in c.table(["gx"])
        True
        """
        C = self.value.shape[0]
        names = list(channels) if channels is not None else [f"ch{c}" for c in range(C)]
        if len(names) != C:
            raise ValueError(f"{len(names)} channel names for {C} channels")
        head = ("fit_noise (composite model, model-error weights)" if self.method == "fit"
                else "read_slopes (the article's reading)")
        lines = [f"{head}: value +- 1 sigma; '<' marks a term the data do not resolve "
                 + ("(Q, K, R: one-sided 95 % bound; B: the floor is not reached or not pinned, the model's "
                    "lowest value, + 1.645 sigma its 95 % bound)"
                    if self.method == "fit" else "(smallest value the curve allows)")]
        rows = []
        resolved = self.resolved_matrix
        for c in range(C):
            sensor = self.sensors[c]
            cells = [names[c], sensor or "-"]
            for j, t in enumerate(TERMS):
                if sensor is None:
                    f, unit = 1.0, "SI"
                else:
                    unit, _si, f = engineering_unit(sensor, t)
                v, s = self.value[c, j] / f, self.sigma_matrix[c, j] / f
                txt = f"{v:.{digits}g} +- {s:.2g}" if resolved[c, j] else f"< {v:.{digits}g}"
                cells.append(f"{txt} {unit}")
            rows.append(cells)
        header = ["channel", "sensor"] + list(TERMS)
        widths = [max(len(header[i]), *(len(r[i]) for r in rows)) for i in range(len(header))]
        lines.append("  ".join(h.ljust(w) for h, w in zip(header, widths)))
        for r in rows:
            lines.append("  ".join(x.ljust(w) for x, w in zip(r, widths)))
        if self.quality:
            models = self.models
            lines.append("goodness of fit and components:")
            for c in range(C):
                lines.append(f"  {names[c]}: {self.quality[c].verdict()}")
                for comp in (models[c].components if models else []):
                    lines.append("      " + self._describe(c, comp))
        return "\n".join(lines)

    def _describe(self, c: int, comp: "_core.NoiseComponent") -> str:
        sensor = self.sensors[c]
        # a component's magnitude is in the unit of the rate, as B is
        unit, _si, f = engineering_unit(sensor, "B") if sensor is not None else ("SI", "", 1.0)
        mag = math.sqrt(comp.weight) / f
        mag_sd = (comp.weight_sd / (2.0 * math.sqrt(comp.weight)) / f) if comp.weight > 0 else float("nan")
        if comp.kind == "gauss_markov":
            return (f"Gauss-Markov: sigma {mag:.4g} +- {mag_sd:.2g} {unit}, correlation time "
                    f"{comp.shape:.4g} +- {comp.shape_sd:.2g} s")
        return (f"sinusoid: amplitude {mag:.4g} +- {mag_sd:.2g} {unit}, frequency {comp.shape:.4g} +- "
                f"{comp.shape_sd:.2g} Hz")

    def __str__(self) -> str:
        return self.table()


def _sensors_and_scale(result: "_core.AllanResult", sensors, unit) -> tuple[tuple, np.ndarray]:
    C = int(result.channels)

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



def _check_result(result, allowed: Optional[tuple] = None) -> None:
    """A result fit_noise and read_slopes can take, in the caller's words; the core checks the statistic
    (the Allan variance's family) and the EDF itself."""
    if not isinstance(result, _core.AllanResult):
        raise TypeError(f"expected an AllanResult, got {type(result).__name__}")
    if allowed is not None and result.statistic not in allowed:
        raise ValueError(f"the slopes are read off an Allan deviation curve: give an {' or '.join(allowed)} result, "
                         f"got {result.statistic}")


def fit_noise(result: AllanResult, *, sensors: Union[str, Sequence[Optional[str]], None] = None,
              unit: Union[str, Sequence[Optional[str]], None] = None, tau_min: float = 0.0,
              tau_max: float = np.inf, detect_filter: bool = True, max_gauss_markov: int = 2,
              max_sinusoids: int = 1, admit_bic: Optional[float] = None) -> NoiseCoefficients:
    """Composite-model fit of an Allan curve, with model-error weights (design note of
    ``include/allanins/noise_fit.hpp``).

    The model is the five power-law terms (Q, N, flicker, K, R) plus, where the data call for them by the
    Bayesian information criterion, up to two first-order Gauss-Markov processes and one sinusoid. Each
    point's weight carries its sampling error (Greenhall-Riley EDF) and a model error estimated from the
    residuals, so that the very precise first points do not decide the whole curve. The leading points
    that a sensor's output filter bends below the white-noise line are found and left out.

    Parameters
    ----------
    result : AllanResult
        An ``oadev`` (preferably on the default octave grid) or ``adev`` result with intervals
        (``confidence`` not None): the EDF of each point sets its sampling weight. Or a ``theoh``,
        ``theobr``, ``totdev`` or ``theo1`` result (:mod:`allanins.stability`), each point weighed by
        its own EDF: TheoBR and TheoH are bias-removed, so their expectation is the Allan variance at
        their tau; plain totdev and Theo1 values are multiplied by SP 1065's bias factor for the point's
        noise type first (not again when computed with ``bias_correction=True``). For the Allan
        deviation plus TheoH at the long end, see :func:`allanins.stability.with_theoh`.
    sensors : "gyro", "accel", or one per channel, optional
        What each channel is; used by :meth:`NoiseCoefficients.table` for the engineering units.
    unit : str or one per channel, optional
        Unit of the data the result was computed from (a key of ``allanins.units.DATA_UNITS``: "rad/s",
        "deg/s", "deg/h", "m/s^2", "g", "mg", or for increments "rad", "deg", "m/s"). The coefficients
        are converted to SI with it, and it implies the sensor. Default: the data were SI.
    tau_min, tau_max : float
        Only points with tau_min <= tau <= tau_max (s) are fitted.
    detect_filter : bool
        Find and leave out the sensor-filter region at the start of the curve (default True).
    max_gauss_markov, max_sinusoids : int
        How many Gauss-Markov processes (default 2) and sinusoids (default 1) the model may admit.
    admit_bic : float, optional
        Decrease of the Bayesian information criterion that admits a Gauss-Markov process or sinusoid.
        Default (None): the value calibrated by simulation so that records of the five-term model get
        an extra component in at most 5 % of channels (the design note).

    Returns
    -------
    NoiseCoefficients
        ``.Q .N .B .K .R`` (SI, one per channel: the estimate, or the 95 % upper bound where
        ``.resolved`` is False), ``.sigma`` (1-sigma), ``.resolved``, ``.quality`` (goodness of fit),
        ``.gauss_markov`` and ``.sinusoids`` (the admitted components), ``.adev(taus)`` (the model's
        curve), ``.table()``. ``B`` is the floor of the fitted model's deviation over the fitted range
        divided by 0.6643 (what a user reads as the bias instability), whatever terms make it.

    Raises
    ------
    ValueError
        Another statistic than oadev / adev / theoh / theobr / totdev / theo1, a result without EDF, an
        unknown unit, a channel with no point in the tau range.
    TypeError
        A result that is not an AllanResult.

    Examples
    --------
    >>> import numpy as np, allanins
    >>> y = np.random.default_rng(0).standard_normal((100_000, 2)) * [1e-3, 2e-3]   # rad/s at 100 Hz
    >>> fit = allanins.fit_noise(allanins.oadev(y, rate=100.0, data_type="rate"), sensors="gyro")
    >>> bool(np.allclose(fit.N, [1e-4, 2e-4], rtol=0.05))          # N = sigma / sqrt(rate), rad/sqrt(s)
    True
    """
    if int(max_gauss_markov) < 0 or int(max_sinusoids) < 0:
        raise ValueError(f"max_gauss_markov and max_sinusoids must be >= 0, got {max_gauss_markov} and {max_sinusoids}")
    extra = {}
    if admit_bic is not None:
        if isinstance(admit_bic, bool) or not isinstance(admit_bic, (int, float)) or not admit_bic >= 0.0 \
                or not np.isfinite(admit_bic):
            raise ValueError(f"admit_bic must be a finite number >= 0, got {admit_bic!r}")
        extra["admit_bic"] = float(admit_bic)
    _check_result(result)
    sens, scale = _sensors_and_scale(result, sensors, unit)
    raw = _core.fit_noise(result, tau_min=float(tau_min), tau_max=float(tau_max), detect_filter=bool(detect_filter),
                          max_gauss_markov=int(max_gauss_markov), max_sinusoids=int(max_sinusoids), **extra)
    return NoiseCoefficients._of(raw, scale, sens)


def read_slopes(result: AllanResult, *, sensors: Union[str, Sequence[Optional[str]], None] = None,
                unit: Union[str, Sequence[Optional[str]], None] = None, min_edf: float = 5.0) -> NoiseCoefficients:
    """The article's (and MATLAB's allanvar example's) reading of the curve.

    B = sigma_min / 0.6643; N on the -1/2 line at tau = 1 s, K on the +1/2 line at 3 s, Q on the -1
    line (Q = sigma tau / sqrt 3), R on the +1 line (R = sigma sqrt 2 / tau); each line is drawn through
    the points whose local slope is within 0.1 of its slope. A term whose slope never appears is an
    upper bound (``resolved`` False); B is resolved only at an interior minimum. Only points with at
    least ``min_edf`` equivalent degrees of freedom are read (0 reads every point: the plain article
    rule, which takes the scatter of the last points for slopes and minima).

    Parameters
    ----------
    result : AllanResult
        An ``oadev`` or ``adev`` result with intervals.
    sensors, unit
        As :func:`fit_noise`.
    min_edf : float
        Points with fewer equivalent degrees of freedom are not read (default 5).

    Returns
    -------
    NoiseCoefficients
        As :func:`fit_noise`, without ``quality``; ``models`` hold the resolved terms of the reading.

    Raises
    ------
    ValueError
        Another statistic than oadev / adev, a result without EDF, fewer than 3 usable points.
    TypeError
        A result that is not an AllanResult.

    Examples
    --------
    >>> import numpy as np, allanins
    >>> y = np.random.default_rng(0).standard_normal(100_000) * 1e-3
    >>> s = allanins.read_slopes(allanins.oadev(y, rate=100.0, data_type="rate"))
    >>> bool(s.resolved.N[0]) and bool(abs(s.N[0] / 1e-4 - 1) < 0.05)
    True
    """
    _check_result(result, ("oadev", "adev"))
    sens, scale = _sensors_and_scale(result, sensors, unit)
    raw = _core.read_slopes(result, min_edf=float(min_edf))
    return NoiseCoefficients._of(raw, scale, sens)
