"""allanins: Allan deviation, IMU noise coefficients and strapdown INS error propagation.

The numerical work runs in a compiled C++17 core (``allanins._core``); this package gives it a
numpy interface. Units are SI unless a name says otherwise (``_deg_per_h``, ``_m_per_s_per_sqrt_h``).
"""
from ._core import __version__
from .allan import AllanResult, adev, deviation, hdev, mdev, oadev, ohdev, tdev

__all__ = [
    "__version__",
    "AllanResult", "deviation", "oadev", "adev", "mdev", "tdev", "hdev", "ohdev",
]
