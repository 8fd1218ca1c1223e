#!/usr/bin/env bash
# What a C++ user pays, in compile time, to include allanins: one translation unit per public header
# (the header and an empty main), one "usage" unit (deviation_with_confidence, fit_noise and the
# article's propagate, bench/compile_cost/usage.cpp), and an Eigen-only baseline (one small inverse),
# each compiled against the *installed* package through find_package(allanins), with -O2, one job at a
# time, in one run. Each unit is compiled REPEAT times (default 2) and the shortest time is kept.
#
#   bench/compile_cost.sh                 # both modes: the compiled library and ALLANINS_HEADER_ONLY
#   MODES=compiled bench/compile_cost.sh  # one mode
#
# Prints a Markdown table (seconds, and the ratio to the Eigen baseline) and checks the floors of
# issue 13: allanins.hpp <= baseline + 1.5 s, usage <= 3 x baseline (in the compiled mode).
set -euo pipefail
src=$(cd "$(dirname "$0")/.." && pwd)
work=${WORK:-$src/build/compile_cost}
modes=${MODES:-compiled header-only}
repeat=${REPEAT:-2}
gen=Ninja
mkdir -p "$work"

headers=$(cd "$src/include/allanins" && ls *.hpp | sed 's/\.hpp$//')

for mode in $modes; do
    case $mode in
        compiled) ho=OFF ;;
        header-only) ho=ON ;;
        *) echo "unknown mode $mode (compiled or header-only)" >&2; exit 2 ;;
    esac
    prefix=$work/prefix-$mode
    echo "== installing allanins ($mode) into $prefix" >&2
    cmake -S "$src" -B "$work/lib-$mode" -G $gen -DCMAKE_BUILD_TYPE=Release -DALLANINS_BUILD_TESTS=OFF \
          -DALLANINS_HEADER_ONLY=$ho -DALLANINS_INSTALL=ON -DCMAKE_INSTALL_PREFIX="$prefix" >/dev/null
    cmake --build "$work/lib-$mode" >/dev/null
    cmake --install "$work/lib-$mode" >/dev/null

    proj=$work/consumer-$mode
    rm -rf "$proj" && mkdir -p "$proj/tu"
    cp "$src/bench/compile_cost/eigen_baseline.cpp" "$src/bench/compile_cost/usage.cpp" "$proj/tu/"
    {
        echo "cmake_minimum_required(VERSION 3.21)"
        echo "project(allanins_compile_cost LANGUAGES CXX)"
        echo "find_package(allanins REQUIRED)"
        echo "add_library(tu_eigen_baseline OBJECT tu/eigen_baseline.cpp)"
        echo "target_link_libraries(tu_eigen_baseline PRIVATE Eigen3::Eigen)"
        echo "target_compile_features(tu_eigen_baseline PRIVATE cxx_std_17)"
        echo "add_library(tu_usage OBJECT tu/usage.cpp)"
        echo "target_link_libraries(tu_usage PRIVATE allanins::allanins)"
        for h in $headers; do
            printf '#include <allanins/%s.hpp>\nint main() { return 0; }\n' "$h" >"$proj/tu/h_$h.cpp"
            echo "add_library(tu_h_$h OBJECT tu/h_$h.cpp)"
            if [ "$h" = spectral ]; then
                echo "if(TARGET allanins::spectral)"
                echo "  target_link_libraries(tu_h_$h PRIVATE allanins::spectral)"
                echo "else()"
                echo "  target_link_libraries(tu_h_$h PRIVATE allanins::allanins)"
                echo "endif()"
            else
                echo "target_link_libraries(tu_h_$h PRIVATE allanins::allanins)"
            fi
        done
    } >"$proj/CMakeLists.txt"
    cmake -S "$proj" -B "$proj/build" -G $gen -DCMAKE_BUILD_TYPE=None -DCMAKE_CXX_FLAGS=-O2 \
          -DCMAKE_PREFIX_PATH="$prefix" >/dev/null
    for ((r = 0; r < repeat; ++r)); do
        echo "== compiling ($mode), pass $((r + 1)) of $repeat" >&2
        ninja -C "$proj/build" -t clean >/dev/null
        ninja -C "$proj/build" -j1 >/dev/null
    done
    # .ninja_log: start end mtime output hash (ms); keep each object's shortest compile.
    awk -v mode="$mode" 'NR > 1 && $4 ~ /\.o$/ {
            n = $4; sub(/^.*\/tu\//, "", n); sub(/\.cpp\.o$/, "", n); t = ($2 - $1) / 1000.0
            if (!(n in best) || t < best[n]) best[n] = t
        } END { for (n in best) printf "%s %s %.2f\n", mode, n, best[n] }' "$proj/build/.ninja_log"
done >"$work/times.txt"

# One table: a row per translation unit, a column per mode.
awk -v modes="$modes" '
    { t[$1 " " $2] = $3; units[$2] = 1; if ($2 == "eigen_baseline") base[$1] = $3 }
    END {
        m = split(modes, mm, " ")
        printf "| translation unit |"; for (i = 1; i <= m; ++i) printf " %s, s | x Eigen |", mm[i]; printf "\n"
        printf "|---|"; for (i = 1; i <= m; ++i) printf "---:|---:|"; printf "\n"
        order[1] = "eigen_baseline"; order[2] = "h_allanins"; order[3] = "usage"; k = 3
        for (u in units) if (u != "eigen_baseline" && u != "h_allanins" && u != "usage") list[++nl] = u
        # (sorted for a stable table)
        for (i = 1; i <= nl; ++i) for (j = i + 1; j <= nl; ++j) if (list[j] < list[i]) { s = list[i]; list[i] = list[j]; list[j] = s }
        for (i = 1; i <= nl; ++i) order[++k] = list[i]
        for (i = 1; i <= k; ++i) {
            u = order[i]; name = u
            if (u ~ /^h_/) { name = "#include <allanins/" substr(u, 3) ".hpp>" }
            if (u == "eigen_baseline") name = "Eigen/Dense + one 3x3 inverse (baseline)"
            if (u == "usage") name = "usage: deviation_with_confidence, fit_noise, propagate"
            printf "| %s |", name
            for (j = 1; j <= m; ++j) { key = mm[j] " " u; if (key in t) printf " %.2f | %.2f |", t[key], t[key] / base[mm[j]]; else printf " - | - |" }
            printf "\n"
        }
        for (j = 1; j <= m; ++j) if (mm[j] == "compiled") {
            b = base["compiled"]; a = t["compiled h_allanins"]; us = t["compiled usage"]
            printf "\nfloors (compiled mode): allanins.hpp %.2f s <= baseline + 1.5 = %.2f s: %s; usage %.2f s <= 3 x baseline = %.2f s: %s\n", a, b + 1.5, (a <= b + 1.5 ? "met" : "NOT met"), us, 3 * b, (us <= 3 * b ? "met" : "NOT met")
        }
    }' "$work/times.txt"
echo
echo "($(c++ --version | head -1); $(nproc) cores; $(date -u +%Y-%m-%d))"
