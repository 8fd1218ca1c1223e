#!/usr/bin/env bash
# One command on a fresh Debian 12 machine (as root): install what is missing, build and install the
# allanins Python package (with its C++ core), then run the built-in demo.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
export PIP_BREAK_SYSTEM_PACKAGES=1 PIP_ROOT_USER_ACTION=ignore PIP_DISABLE_PIP_VERSION_CHECK=1
PY=${PYTHON:-python3}
echo "== pip install . (builds the C++ core)"
"$PY" -m pip install -q .
"$PY" -m allanins demo "$@"
