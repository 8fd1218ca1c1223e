"""The CSV readers: polars (the fast path, when installed) and numpy.loadtxt (the fallback) read the
same numbers and refuse malformed files with the same messages."""
import importlib.util

import numpy as np
import pytest

from allanins import io

import test_malformed as malformed

ENGINES = ["numpy"] + (["auto"] if importlib.util.find_spec("polars") else [])


@pytest.fixture(params=ENGINES)
def engine(request, monkeypatch):
    monkeypatch.setattr(io, "CSV_ENGINE", request.param)
    return request.param


@pytest.mark.parametrize("case", list(malformed.CASES))
def test_both_readers_name_the_problem(tmp_path, capsys, engine, case):
    malformed.test_analyze_refuses_a_malformed_recording_and_writes_nothing(tmp_path, capsys, case)


def test_decimal_epoch_seconds_are_exact(tmp_path, engine):
    # 1.7e9 s in float64 keeps only ~0.24 us: the readers must keep the 1 us digits of the text
    path = tmp_path / "r.csv"
    k = np.arange(3000)
    with open(path, "w") as fh:
        fh.write("t,gx,gy,gz\n")
        for i in k:
            us = 123456 + 10000 * int(i)  # 10 ms steps written as decimal seconds
            fh.write(f"{1700000000 + us // 1_000_000}.{us % 1_000_000:06d},{i % 7 * 0.1:.1f},0.2,0.3\n")
    r = io.read_csv(str(path), gyro_unit="deg/s")
    np.testing.assert_allclose(np.diff(r.t), 0.01, rtol=0, atol=1e-9)
    assert r.t[0] == 0.0
    np.testing.assert_allclose(r.gyro[:, 0], np.deg2rad((k % 7) * 0.1), rtol=1e-15)


def test_integer_nanoseconds_are_exact(tmp_path, engine):
    path = tmp_path / "r.csv"
    t = 1_700_000_000_000_000_000 + np.arange(2000, dtype=np.int64) * 1_000_001  # 1.000001 ms steps
    with open(path, "w") as fh:
        fh.write("timestamp,gx,gy,gz\n")
        for ti in t:
            fh.write(f"{ti},1,2,3\n")
    r = io.read_csv(str(path), gyro_unit="rad/s", time_unit="ns")
    np.testing.assert_allclose(np.diff(r.t), 1.000001e-3, rtol=0, atol=1e-12)


def test_the_readers_agree_on_a_file_with_comments_and_spaces(tmp_path, monkeypatch):
    path = tmp_path / "r.csv"
    rng = np.random.default_rng(2)
    x = rng.standard_normal((500, 3))
    with open(path, "w") as fh:
        fh.write("t,gx,gy,gz\n")
        for i, row in enumerate(x):
            if i == 250:
                fh.write("# a comment in the middle\n")
            fh.write(f"{i / 100:.2f}, {row[0]:.9g},{row[1]:.9g},{row[2]:.9g}\n")
    got = {}
    for eng in ("numpy", "auto"):
        monkeypatch.setattr(io, "CSV_ENGINE", eng)
        got[eng] = io.read_csv(str(path), gyro_unit="rad/s")
    np.testing.assert_array_equal(got["numpy"].gyro, got["auto"].gyro)
    np.testing.assert_allclose(got["auto"].gyro, x, rtol=1e-8)


def test_progress_is_reported(tmp_path, engine):
    path = tmp_path / "r.csv"
    with open(path, "w") as fh:
        fh.write("t,gx,gy,gz\n" + "".join(f"{i / 100:.2f},1,2,3\n" for i in range(1000)))
    seen = []
    io.load(str(path), gyro_unit="rad/s", progress=seen.append)
    if engine == "auto":
        assert seen and seen[-1] == pytest.approx(1.0)
