"""The committed type stub python/allanins/_core.pyi is what pybind11-stubgen makes of the compiled
module: a binding changed without regenerating the stub fails here (regenerate as the stub's first
lines say)."""
import pathlib
import subprocess
import sys

import allanins._core

STUB = pathlib.Path(__file__).resolve().parents[2] / "python" / "allanins" / "_core.pyi"


def test_the_committed_stub_matches_the_compiled_module(tmp_path):
    run = subprocess.run([sys.executable, "-m", "pybind11_stubgen", "allanins._core", "-o", str(tmp_path)],
                         capture_output=True, text=True, timeout=120)
    assert run.returncode == 0, run.stderr
    generated = (tmp_path / "allanins" / "_core.pyi").read_text().splitlines()
    committed = STUB.read_text().splitlines()
    # the committed file carries two comment lines (how to regenerate it) before the generated text
    assert committed[0].startswith("#") and committed[1].startswith("#")
    body = committed[2:]
    diff = [f"line {i + 3}: committed {a!r} / generated {b!r}"
            for i, (a, b) in enumerate(zip(body, generated)) if a != b]
    assert len(body) == len(generated) and not diff, (
        f"python/allanins/_core.pyi is stale for {allanins._core.__file__}: "
        f"{len(body)} vs {len(generated)} lines; first differences: {diff[:5]}")
