"""The run-time choice of the Allan kernels' instruction set, and its cap ALLANINS_ISA.

scripts/test.sh runs the Allan and confidence tests again under each cap; here each level is forced in a
fresh interpreter and must give the same deviations and intervals as the others (to rounding)."""
import json
import os
import subprocess
import sys

import numpy as np

from allanins import _core

LEVELS = ["baseline", "avx2", "avx512"]

_CHILD = r"""
import json, sys
import numpy as np
import allanins
from allanins import _core
y = np.random.default_rng(5).standard_normal((20000, 2))
r = allanins.oadev(y, rate=10.0, taus=16)
h = allanins.ohdev(y.astype(np.float32), rate=10.0, taus="octave", confidence=None)
print(json.dumps({"level": str(_core.simd_level()), "dev": r.dev.tolist(), "lo": r.dev_lo.tolist(),
                  "alpha": r.alpha.tolist(), "h": h.dev.tolist()}))
"""


def _run(level):
    env = dict(os.environ, ALLANINS_ISA=level)
    p = subprocess.run([sys.executable, "-c", _CHILD], env=env, capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stderr
    return json.loads(p.stdout.strip().splitlines()[-1])


def test_level_is_one_of_three():
    assert _core.simd_level() in LEVELS
    cap = os.environ.get("ALLANINS_ISA")
    if cap:
        assert LEVELS.index(_core.simd_level()) <= LEVELS.index(cap)


def test_every_level_gives_the_same_answer():
    results = {lvl: _run(lvl) for lvl in LEVELS}
    assert results["baseline"]["level"] == "baseline"
    # a cap above what the CPU has gives the CPU's level
    assert LEVELS.index(results["avx2"]["level"]) <= 1
    ref = results["baseline"]
    for lvl in LEVELS[1:]:
        got = results[lvl]
        # only the order of the additions differs between levels
        np.testing.assert_allclose(got["dev"], ref["dev"], rtol=1e-12)
        np.testing.assert_allclose(got["lo"], ref["lo"], rtol=1e-12)
        np.testing.assert_allclose(got["h"], ref["h"], rtol=1e-12)
        assert got["alpha"] == ref["alpha"]


def test_a_bad_cap_is_refused_by_name():
    env = dict(os.environ, ALLANINS_ISA="sse9")
    code = "import numpy as np, allanins\nallanins.oadev(np.ones(100) + np.arange(100.0), rate=1.0)"
    p = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, timeout=120)
    assert p.returncode != 0
    assert "ALLANINS_ISA" in p.stderr and "sse9" in p.stderr
    assert "InvalidArgument" in p.stderr.strip().splitlines()[-1]  # a ValueError, not a crash
