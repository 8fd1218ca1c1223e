#!/usr/bin/env bash
# Runs every test: the C++ tests (ctest, the Allan ones at every instruction-set level), the same again
# under AddressSanitizer and UndefinedBehaviorSanitizer; then the Python wheel is built once, installed,
# and pytest runs (the Allan tests again at each level), the fuzzers run for a bounded time, and the
# same wheel is installed in a fresh virtual environment where `allanins demo` must work or name the
# extra it needs.
set -euo pipefail
cd "$(dirname "$0")/.."
SECONDS=0
# each section says when it starts (seconds since the start), so that a slow CI names its slow part
section() { echo "== $* [${SECONDS} s]"; }
JOBS=${JOBS:-$(nproc)}
PY=${PYTHON:-python3}
export PIP_BREAK_SYSTEM_PACKAGES=1 PIP_ROOT_USER_ACTION=ignore PIP_DISABLE_PIP_VERSION_CHECK=1

section "C++ tests (Release, the portable default build)"
cmake -S . -B build/release -G Ninja -DCMAKE_BUILD_TYPE=Release -DALLANINS_BUILD_TESTS=ON \
      -DALLANINS_BUILD_BENCH=ON -DALLANINS_NATIVE=OFF >/dev/null
cmake --build build/release -j"$JOBS"
ctest --test-dir build/release -j"$JOBS" --output-on-failure

section "C++ tests under AddressSanitizer + UndefinedBehaviorSanitizer"
san="-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer"
# -O1 without debug information keeps the sanitized build quick; the sanitizers still see every access.
cmake -S . -B build/sanitize -G Ninja -DCMAKE_BUILD_TYPE=None -DALLANINS_BUILD_TESTS=ON \
      -DALLANINS_OPENMP=OFF -DCMAKE_CXX_FLAGS="-O1 $san" -DCMAKE_EXE_LINKER_FLAGS="$san" \
      -DCMAKE_SHARED_LINKER_FLAGS="$san" >/dev/null
cmake --build build/sanitize -j"$JOBS"
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
    ctest --test-dir build/sanitize -j"$JOBS" --output-on-failure -E '^consumer\.|MonteCarlo|^isa_'
# (the consumer builds are not sanitized, and the Monte Carlo statistics run only in the Release pass:
#  the same code paths, thousands of times over)
# (and the runs with the kernels capped at a lower instruction set, isa_*, only there too)

section "Python package and tests"
rm -rf build/wheel
"$PY" -m pip wheel -q --no-deps . -w build/wheel
wheel=$(ls build/wheel/allanins-*.whl)
"$PY" -m pip install -q --force-reinstall --no-deps "$wheel"
"$PY" -m pytest -q
for isa in baseline avx2; do
    section "Allan tests with the kernels capped at $isa"
    ALLANINS_ISA=$isa "$PY" -m pytest -q tests/python/test_allan.py tests/python/test_confidence.py \
        tests/python/test_simd.py tests/python/test_properties.py
done

section "fuzzing (bounded)"
PYTHON="$PY" scripts/fuzz.sh

section "clean install: the wheel in a fresh virtual environment, then allanins demo"
venv="$PWD/build/venv-clean"
rm -rf "$venv"
"$PY" -m venv "$venv"
"$venv/bin/python" -m pip install -q "$wheel"
demo=$(mktemp -d)
set +e
(cd "$demo" && "$venv/bin/allanins" demo --quiet --out "$demo/out" >"$demo/stdout" 2>"$demo/stderr")
rc=$?
set -e
if [ $rc -eq 0 ]; then
    echo "allanins demo works in a clean install"
elif [ $rc -eq 2 ] && [ "$(wc -l <"$demo/stderr")" -eq 1 ] && grep -q "pip install" "$demo/stderr"; then
    echo "allanins demo names the extra it needs: $(cat "$demo/stderr")"
else
    echo "allanins demo failed in a clean install (exit $rc):"
    cat "$demo/stderr"
    exit 1
fi
rm -rf "$demo"
section "all tests passed"
