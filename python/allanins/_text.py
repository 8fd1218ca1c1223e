"""How a user's value is shown in an error message: as Python writes it, so that a message reads
"got 1.5" or "got [0.0, -1.0, 2.0]" whatever the value's type, never "np.float64(1.5)" or "array([...])"."""
from __future__ import annotations

import numpy as np

__all__ = ["shown"]


def shown(value) -> str:
    """repr() of ``value`` with numpy scalars as plain numbers and numpy arrays as (nested) lists."""
    if isinstance(value, np.generic):
        return repr(value.item())
    if isinstance(value, np.ndarray):
        return repr(value.tolist())
    if isinstance(value, (list, tuple)):
        inner = ", ".join(shown(v) for v in value)
        return f"[{inner}]" if isinstance(value, list) else f"({inner}{',' if len(value) == 1 else ''})"
    return repr(value)
