"""Units and constants have one home, include/allanins/units.hpp: the Python constants are read from the
compiled core and equal their definitions, and no other source file types a conversion of its own."""
from __future__ import annotations

import math
import re
import tokenize
from pathlib import Path

import pytest

from allanins import units

ROOT = Path(__file__).resolve().parents[2]


def test_the_constants_are_their_definitions():
    # independent values: IEEE Std 952 / docs/model.md section 2 (sqrt(h) = 60 sqrt(s), deg = pi/180 rad)
    expected = {
        "PI": math.pi, "SECOND": 1.0, "MINUTE": 60.0, "HOUR": 3600.0, "SQRT_HOUR": 60.0,
        "DEG": math.pi / 180.0, "ARCMIN": math.pi / 180.0 / 60.0, "ARCSEC": math.pi / 180.0 / 3600.0,
        "G0": 9.80665, "MG": 9.80665e-3, "UG": 9.80665e-6,
        "DEG_PER_S": math.pi / 180.0, "DEG_PER_H": math.pi / 180.0 / 3600.0,
        "DEG_PER_SQRT_H": math.pi / 180.0 / 60.0, "DEG_PER_H_PER_SQRT_H": math.pi / 180.0 / 3600.0 / 60.0,
        "DEG_PER_H2": math.pi / 180.0 / 3600.0 ** 2, "M_PER_S_PER_SQRT_H": 1.0 / 60.0, "M_PER_S_PER_H": 1.0 / 3600.0,
        "M_PER_S2_PER_SQRT_H": 1.0 / 60.0, "M_PER_S2_PER_H": 1.0 / 3600.0, "UG_PER_SQRT_HZ": 9.80665e-6,
    }
    for name, value in expected.items():
        assert getattr(units, name) == pytest.approx(value, rel=1e-15), name
    assert set(expected) | {"TERMS", "SENSORS", "DATA_UNITS", "engineering_unit", "to_engineering",
                            "from_engineering", "data_unit"} == set(units.__all__)
    # the engineering-unit table uses the same constants
    assert units.engineering_unit("gyro", "N")[2] == units.DEG_PER_SQRT_H
    assert units.engineering_unit("gyro", "B")[2] == units.DEG_PER_H
    assert units.engineering_unit("accel", "N")[2] == units.M_PER_S_PER_SQRT_H


# A conversion typed out: pi over 180 (either way round), the digits of pi or of standard gravity,
# 3600 (s per hour), or a product or quotient by 60 (s per minute, sqrt(s) per sqrt(h)).
STRAY = [
    (re.compile(r"pi\s*/\s*180"), "pi / 180"),
    (re.compile(r"180(\.0*)?\s*/\s*(math\.|np\.|numpy\.)?pi\b"), "180 / pi"),
    (re.compile(r"3\.14159"), "the digits of pi"),
    (re.compile(r"9\.80665"), "standard gravity"),
    (re.compile(r"(?<![\w.])3600(\.0*)?(?![\w.])"), "3600"),
    (re.compile(r"[*/]\s*60(\.0*)?(?![\w.])"), "a factor of 60"),
]


def _python_code_lines(path: Path):
    """(line number, the line's code without strings and comments) of a Python file."""
    lines: dict = {}
    with open(path, "rb") as fh:
        for tok in tokenize.tokenize(fh.readline):
            if tok.type in (tokenize.STRING, tokenize.COMMENT, tokenize.ENCODING, tokenize.NL, tokenize.NEWLINE):
                continue
            if getattr(tokenize, "FSTRING_MIDDLE", None) == tok.type:
                continue
            lines.setdefault(tok.start[0], []).append(tok.string)
    # tokens joined by spaces, attribute dots closed up again: "math . pi / 180" -> "math.pi / 180"
    return [(no, re.sub(r"\s*\.\s*(?=[A-Za-z_])", ".", " ".join(parts))) for no, parts in sorted(lines.items())]


def _cpp_code_lines(path: Path):
    """(line number, the line's code without comments and string literals) of a C++ file."""
    text = path.read_text()
    # blank out comments and strings, keeping the newlines so that line numbers stay
    # (raw string literals R"d(...)d" first: the bindings' docstrings, examples with numbers in them)
    pattern = re.compile(r'R"([^(\s]*)\(.*?\)\1"|//[^\n]*|/\*.*?\*/|"(?:\\.|[^"\\\n])*"|\'(?:\\.|[^\'\\\n])*\'',
                         re.S)
    code = pattern.sub(lambda m: re.sub(r"[^\n]", " ", m.group(0)), text)
    return list(enumerate(code.splitlines(), start=1))


def _strays(files, reader):
    found = []
    for path in files:
        for no, code in reader(path):
            for rx, what in STRAY:
                if rx.search(code):
                    where = path.relative_to(ROOT) if ROOT in path.parents else path.name
                    found.append(f"{where}:{no}: {what}: {code.strip()}")
    return found


def test_no_python_module_types_its_own_conversion():
    files = [p for p in (ROOT / "python" / "allanins").rglob("*.py") if p.name != "units.py"]
    assert len(files) > 10
    assert _strays(files, _python_code_lines) == []


def test_no_cpp_source_types_its_own_conversion():
    files = [p for d in ("include", "src", "python/src") for p in (ROOT / d).rglob("*.[ch]pp")
             if p.name != "units.hpp"]
    assert len(files) > 20
    assert _strays(files, _cpp_code_lines) == []


def test_the_scan_finds_what_it_looks_for(tmp_path):
    """The checks above can fail: each pattern is caught in code, and none in a comment or a string."""
    py = tmp_path / "m.py"
    py.write_text("import math\nA = math.pi / 180.0\nB = 9.80665\n# C = 3600.0\nD = 'x * 60'\nE = t / 60.0\n"
                  "F = 180 / math.pi\nG = 3600\n")
    hits = [h.split(": ")[1] for h in _strays([py], _python_code_lines)]
    assert hits == ["pi / 180", "standard gravity", "a factor of 60", "180 / pi", "3600"]
    cpp = tmp_path / "m.hpp"
    cpp.write_text('double a = 3.14159265 / 180.0;  // 9.80665\nconst char* s = "3600";\n/* x * 60 */ double b = h * 3600.0;\n')
    hits = [h.split(": ")[1] for h in _strays([cpp], _cpp_code_lines)]
    assert hits == ["the digits of pi", "3600"]
