#!/usr/bin/env bash
# Runs every test, as CI does (.ci/run calls this script and nothing else):
#  - ruff on the Python package and its tests, mypy on the package (config in pyproject.toml);
#  - the C++ tests (ctest, the Allan ones at every instruction-set level) of the Release build (GCC), and
#    the consumer projects (find_package, add_subdirectory, header-only, the FFTW part, the examples);
#  - the C++ tests again, built by Clang, in two passes (every program is in one of them):
#    - the error model's programs (and the noise fit on synthesized records) at -O0, linked against the
#      core GCC built, with the core's error-model units for double (and its sensor bridge) parsed and
#      instantiated by Clang (-fsyntax-only, its warnings as errors; the float units are the same
#      templates, the statistics' units are compiled in full by the next pass): about 135 CPU s cold.
#      Compiling the core's error model with Clang as well (about 250 CPU s more at -O1; -O0 runs its
#      tests in 560 s instead of 10) would take a cold CI past 12 minutes;
#    - the statistics (Allan, confidence, total and Theo, segments, noise fit, SIMD kernels, units, PSD
#      and synthesis), as headers only under AddressSanitizer and UndefinedBehaviorSanitizer: the
#      header-only form and the sanitizers in one build (as headers only under the sanitizers the
#      error-model programs cost test_conventions 203, test_sensor_bridge 120, test_propagator 116,
#      test_trajectory 19, test_rk4 15 CPU s);
#    with --slow, every C++ test program under the sanitizers, the core compiled by Clang;
#  - the Python wheel built once (no build isolation: the dependencies are installed) and repaired by
#    auditwheel, installed, and pytest (the Allan tests again at each instruction-set level);
#  - the fuzzers replaying their corpus and their regressions (scripts/fuzz.sh runs them for a bounded
#    time, on demand);
#  - the same wheel (self-contained: scripts/wheel.sh) in a fresh virtual environment with the system's Eigen
#    and FFTW hidden, where `allanins demo` on a short record must work (scripts/check-wheel.sh).
# The project's own targets build with -Werror (ALLANINS_WERROR). With ccache installed every compiler
# call goes through it (CCACHE_DIR, default ~/.cache/ccache), so a second run, or the wheel after the
# Release build, compiles little.
# Lint and types, which use one core, run beside the Release build.
#   bash scripts/test.sh          # CI: everything but the statistical tests that take minutes
#   bash scripts/test.sh --slow   # those too (pytest's `slow` marker), and every C++ test under the sanitizers
set -euo pipefail
cd "$(dirname "$0")/.."
slow=0
for arg in "$@"; do
    case "$arg" in
        --slow) slow=1 ;;
        *) echo "usage: scripts/test.sh [--slow]" >&2; exit 2 ;;
    esac
done
SECONDS=0
JOBS=${JOBS:-$(nproc)}
PY=${PYTHON:-python3}
export PIP_BREAK_SYSTEM_PACKAGES=1 PIP_ROOT_USER_ACTION=ignore PIP_DISABLE_PIP_VERSION_CHECK=1

# Each section says when it starts, and the table at the end (also on a failure) how long each took, so
# that a slow CI names its slow part: the wall clock, and the CPU time of the programs it ran (user +
# system, which a machine shared with other work does not inflate).
names=() starts=() cpus=()
tick=$(getconf CLK_TCK)
# CPU seconds used so far by the finished children of this shell: cutime + cstime of /proc/<pid>/stat
cpu_s() { awk -v tick="$tick" '{ printf "%d", ($16 + $17) / tick }' "/proc/$$/stat"; }
section() { names+=("$*"); starts+=("$SECONDS"); cpus+=("$(cpu_s)"); echo "== $* [${SECONDS} s]"; }
times_table() {
    local rc=$? i end cpu_end
    cpu_end=$(cpu_s)
    echo "== section times: wall s, CPU s"
    for i in "${!names[@]}"; do
        end=${starts[$((i + 1))]:-$SECONDS}
        printf '%6d %6d  %s\n' $((end - ${starts[$i]})) $((${cpus[$((i + 1))]:-$cpu_end} - ${cpus[$i]})) "${names[$i]}"
    done
    printf '%6d %6d  total (load average now: %s)\n' "$SECONDS" "$cpu_end" "$(cut -d' ' -f1-3 /proc/loadavg)"
    if command -v ccache >/dev/null; then ccache --show-stats 2>/dev/null | grep -E "Hits|Misses" | head -3; fi
    return $rc
}
trap times_table EXIT

# One name for GCC in every build: scikit-build-core sets CXX from Python's sysconfig (g++) when it is
# unset, CMake alone takes /usr/bin/c++, and ccache counts the two names as two compilers.
export CXX=${CXX:-g++}
# The compilers allocate hundreds of MB per unit: glibc's malloc is asked to back its memory with
# transparent huge pages (glibc 2.35+, where the kernel allows them on request; ignored elsewhere), which
# takes 6-7 % off GCC's time here (test_aided: 27.0 -> 25.4 CPU s) and 3-4 % off Clang's. For the builds
# only: the Python tests after them, some of which measure their memory, run with the caller's setting.
callers_tunables=${GLIBC_TUNABLES-}
export GLIBC_TUNABLES=${GLIBC_TUNABLES:+$GLIBC_TUNABLES:}glibc.malloc.hugetlb=1
if command -v ccache >/dev/null; then
    # CMake (3.17+) takes the launcher from the environment, so the nested builds (the wheel's, the
    # consumer projects') use it too; paths under the checkout are hashed relative to it, so a fresh
    # clone elsewhere hits what another clone compiled.
    export CMAKE_CXX_COMPILER_LAUNCHER=ccache CCACHE_BASEDIR="$PWD"
    ccache --zero-stats >/dev/null
fi
pytest_args=(-q --durations=15)
[ $slow -eq 1 ] || pytest_args+=(-m "not slow")

# The checks that use one core run beside other work: `beside F` starts the function F in the background,
# its output kept; `collect F` waits for it, shows that output under F's name and fails when F failed.
# side_by_side A B runs A and B at once, shows both after both end, and fails when either failed.
declare -A beside_pid beside_log
beside() {
    if [ -n "${beside_pid[$1]:-}" ]; then echo "scripts/test.sh: $1 is already running beside" >&2; return 2; fi
    beside_log[$1]=$(mktemp)
    ( "$1" ) >"${beside_log[$1]}" 2>&1 & beside_pid[$1]=$!
}
collect() {
    local rc=0
    wait "${beside_pid[$1]}" || rc=$?
    echo "-- $1 (exit $rc)"; cat "${beside_log[$1]}"; rm -f "${beside_log[$1]}"
    unset "beside_pid[$1]" "beside_log[$1]"
    return $rc
}
side_by_side() {
    local rc=0
    beside "$1"; beside "$2"
    collect "$1" || rc=1
    collect "$2" || rc=1
    return $rc
}

# Lint and types take one core for about 20 s: they run beside the Release build (which the second core
# alone would not finish sooner), and are collected when its tests end.
# (ruff over the package and its tests; bench/ is not linted yet: 10 findings, none a bug)
lint_and_types() { "$PY" -m ruff check python/allanins tests/python && "$PY" -m mypy; }
section "C++ tests (Release, GCC, the portable default build), beside lint and types (ruff, mypy)"
beside lint_and_types
cmake -S . -B build/release -G Ninja -DCMAKE_BUILD_TYPE=Release -DALLANINS_BUILD_TESTS=ON \
      -DALLANINS_BUILD_BENCH=ON -DALLANINS_NATIVE=OFF -DALLANINS_WERROR=ON >/dev/null
cmake --build build/release -j"$JOBS"
# one job more than cores: the consumer tests spend part of their time configuring (CMake), not compiling
ctest --test-dir build/release -j$((JOBS + 1)) --output-on-failure
collect lint_and_types

# The second compiler over the rest of the C++ tests (the header says what each Clang pass builds, and
# why the core's error model is not compiled by Clang outside --slow; src/CMakeLists.txt which of the
# core's units Clang checks with -fsyntax-only). Every test program is in one of the two Clang lists
# (checked here).
sanitized_programs='allan|confidence|noise_fit|psd|segments|simd|synth|total|units'
clang_programs='aided|conventions|error_dynamics|error_model|local_level|propagator|rk4|sensor_bridge|synth_fit|trajectory'
for src in tests/cpp/test_*.cpp; do
    name=$(basename "$src" .cpp)
    if ! [[ $name =~ ^test_($sanitized_programs|$clang_programs)$ ]]; then
        echo "scripts/test.sh: $name is in neither Clang list (sanitized_programs, clang_programs)" >&2
        exit 1
    fi
done
if [ $slow -eq 0 ]; then
    section "C++ tests of the error model (Clang -O0, against the core GCC built; the core checked by Clang -fsyntax-only)"
    core_libs=""
    # the core links OpenMP's runtime where GCC found it (grep reads all of nm's output: with -q it would
    # stop at the first match, and pipefail would count nm's broken pipe as a failure)
    if nm build/release/src/liballanins.a 2>/dev/null | grep ' U GOMP_' >/dev/null; then core_libs=gomp; fi
    # -O0: Clang's warnings do not depend on the optimisation, the tests' time is in the GCC-built core
    # (the same 12 s wall at -O0 and -O1), and the programs compile in 113 CPU s against 130 at -O1
    cmake -S . -B build/clang -G Ninja -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=None -DCMAKE_CXX_FLAGS=-O0 \
          -DALLANINS_PREBUILT_CORE="$PWD/build/release/src/liballanins.a" -DALLANINS_PREBUILT_CORE_LIBS="$core_libs" \
          -DALLANINS_OPENMP=OFF -DALLANINS_INSTALL=OFF -DALLANINS_WERROR=ON -DALLANINS_BUILD_TESTS=ON \
          -DALLANINS_TEST_PROGRAMS="^test_($clang_programs)\$" >/dev/null
    cmake --build build/clang -j"$JOBS"
    ctest --test-dir build/clang -j"$JOBS" --output-on-failure -E '^consumer\.'
fi

san="-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer"
if [ $slow -eq 1 ]; then
    sanitized=(-DALLANINS_HEADER_ONLY=OFF -DALLANINS_TEST_PROGRAMS=".*" -DALLANINS_TEST_UNOPTIMIZED=)
    section "C++ tests (Clang) under AddressSanitizer + UndefinedBehaviorSanitizer, every program"
else
    # the statistics' programs, as headers only: each compiles what it uses
    # (-O0 for the three whose compile at -O1 costs more than their tests gain: test_noise_fit compiles
    #  in 22 CPU s against 46 and its tests run 17 s against 3; test_segments 7 against 14 and 0.4
    #  against 0.1; test_confidence 7 against 17 and 9 against 1.4. The others' tests run 3-7 times
    #  longer at -O0 than their compile saves.)
    sanitized=(-DALLANINS_HEADER_ONLY=ON -DALLANINS_TEST_PROGRAMS="^test_($sanitized_programs)\$"
               -DALLANINS_TEST_UNOPTIMIZED='^test_(noise_fit|segments|confidence)$')
    section "C++ tests of the statistics (Clang, headers only) under AddressSanitizer + UndefinedBehaviorSanitizer"
fi
# -O1 without debug information keeps the sanitized build quick; the sanitizers still see every access.
cmake -S . -B build/sanitize -G Ninja -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=None "${sanitized[@]}" \
      -DALLANINS_BUILD_TESTS=ON -DALLANINS_OPENMP=OFF -DALLANINS_WERROR=ON -DCMAKE_CXX_FLAGS="-O1 $san" \
      -DCMAKE_EXE_LINKER_FLAGS="$san" -DCMAKE_SHARED_LINKER_FLAGS="$san" >/dev/null
cmake --build build/sanitize -j"$JOBS"
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
    ctest --test-dir build/sanitize -j"$JOBS" --output-on-failure -E '^consumer\.|MonteCarlo|^isa_'
# (the consumer builds are not sanitized, and the Monte Carlo statistics run only in the Release pass:
#  the same code paths, thousands of times over)
# (and the runs with the kernels capped at a lower instruction set, isa_*, only there too)

section "Python wheel (no build isolation, repaired by auditwheel: FFTW inside), installed"
# the same flags as the Release build, so that ccache serves the core's objects compiled there
bash scripts/wheel.sh -Ccmake.define.ALLANINS_WERROR=ON
wheel=$(ls build/wheelhouse/allanins-*.whl)
"$PY" -m pip install -q --force-reinstall --no-deps "$wheel"

section "Python tests"
if [ -n "$callers_tunables" ]; then export GLIBC_TUNABLES="$callers_tunables"; else unset GLIBC_TUNABLES; fi
# in $JOBS processes (pytest-xdist; each test makes its own files under tmp_path): most of the suite is
# Python and single-threaded, so one process alone kept the second core idle half of the time
xdist=()
"$PY" -c "import xdist" 2>/dev/null && [ "$JOBS" -gt 1 ] && xdist=(-n "$JOBS")
"$PY" -m pytest "${pytest_args[@]}" "${xdist[@]}"
allan_tests() {
    ALLANINS_ISA=$1 "$PY" -m pytest -p no:cacheprovider "${pytest_args[@]}" tests/python/test_allan.py \
        tests/python/test_confidence.py tests/python/test_simd.py tests/python/test_properties.py
}
capped_at_baseline() { allan_tests baseline; }
capped_at_avx2() { allan_tests avx2; }
fuzz_replay() { PYTHON="$PY" scripts/fuzz.sh --replay; }
clean_install() { bash scripts/check-wheel.sh "$wheel"; }

section "Allan tests with the kernels capped at baseline and at avx2, side by side"
side_by_side capped_at_baseline capped_at_avx2

# (Sphinx runs on both cores, -j2 and the tutorials' kernels: beside the fuzzers and the clean install it
#  took 60 s wall against 56 after them)
section "documentation: Sphinx, warnings as errors, the tutorials executed"; PYTHON="$PY" bash scripts/docs.sh

# the clean install: the wheel in a fresh virtual environment, Eigen and FFTW hidden, allanins demo on 15 min
section "fuzzers (replay of the corpus and the regressions) beside the clean install of the wheel"
side_by_side fuzz_replay clean_install
section "all tests passed"
