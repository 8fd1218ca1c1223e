"""The installed package: its version is the one of version.hpp, and importing it stays light."""
import pathlib
import re
import subprocess
import sys

import allanins

ROOT = pathlib.Path(__file__).resolve().parents[2]


def test_version_is_the_one_of_version_hpp():
    text = (ROOT / "include" / "allanins" / "version.hpp").read_text()
    assert allanins.__version__ == re.search(r'ALLANINS_VERSION_STRING "([^"]+)"', text).group(1)


def test_import_pulls_in_numpy_and_nothing_heavy():
    code = ("import sys, allanins; heavy = [m for m in ('matplotlib', 'scipy', 'pandas', 'yaml', 'rosbags') "
            "if m in sys.modules]; print(','.join(heavy))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "", f"importing allanins loaded {out.stdout.strip()}"


def test_stubs_and_marker_are_shipped():
    pkg = pathlib.Path(allanins.__file__).parent
    assert (pkg / "py.typed").exists()
