#!/usr/bin/env bash
# Runs every test: the C++ tests (ctest), the same again under AddressSanitizer and
# UndefinedBehaviorSanitizer, then the Python package is built and installed and pytest runs.
set -euo pipefail
cd "$(dirname "$0")/.."
JOBS=${JOBS:-$(nproc)}
PY=${PYTHON:-python3}
export PIP_BREAK_SYSTEM_PACKAGES=1 PIP_ROOT_USER_ACTION=ignore PIP_DISABLE_PIP_VERSION_CHECK=1

echo "== C++ tests (Release)"
cmake -S . -B build/release -G Ninja -DCMAKE_BUILD_TYPE=Release -DALLANINS_BUILD_TESTS=ON \
      -DALLANINS_BUILD_BENCH=ON -DALLANINS_NATIVE=ON >/dev/null
cmake --build build/release -j"$JOBS"
ctest --test-dir build/release -j"$JOBS" --output-on-failure

echo "== C++ tests under AddressSanitizer + UndefinedBehaviorSanitizer"
san="-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer"
# -O1 without debug information keeps the sanitized build quick; the sanitizers still see every access.
cmake -S . -B build/sanitize -G Ninja -DCMAKE_BUILD_TYPE=None -DALLANINS_BUILD_TESTS=ON \
      -DALLANINS_OPENMP=OFF -DCMAKE_CXX_FLAGS="-O1 $san" -DCMAKE_EXE_LINKER_FLAGS="$san" \
      -DCMAKE_SHARED_LINKER_FLAGS="$san" >/dev/null
cmake --build build/sanitize -j"$JOBS"
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
    ctest --test-dir build/sanitize -j"$JOBS" --output-on-failure -E '^consumer\.|MonteCarlo'
# (the consumer builds are not sanitized, and the Monte Carlo statistics run only in the Release pass:
#  the same code paths, thousands of times over)

echo "== Python package and tests"
"$PY" -m pip install -q .
"$PY" -m pytest -q
