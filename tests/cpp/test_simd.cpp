// The run-time dispatch of the Allan kernels (detail/simd.hpp): every level this CPU has computes the
// sums of the definition, and ALLANINS_ISA caps the level or is refused by name.
#include <gtest/gtest.h>

#include <allanins/allan.hpp>
#include <allanins/detail/allan_kernels.hpp>  // the kernels of each level, called directly

#include <cstdint>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include "expect_throw.hpp"

namespace {

using allanins::SimdLevel;

std::vector<SimdLevel> levels_here() {
    std::vector<SimdLevel> out;
    for (SimdLevel l : {SimdLevel::baseline, SimdLevel::avx2, SimdLevel::avx512})
        if (static_cast<int>(l) <= static_cast<int>(allanins::detail::simd_level_supported())) out.push_back(l);
    return out;
}

// sum over i < len of the squared Order-th difference at m, in long double
long double direct(const std::vector<double>& u, int order, std::int64_t len, std::int64_t m) {
    long double s = 0.0L;
    for (std::int64_t i = 0; i < len; ++i) {
        const auto at = [&](std::int64_t k) { return static_cast<long double>(u[static_cast<std::size_t>(k)]); };
        const long double d = order == 2 ? at(i + 2 * m) - 2.0L * at(i + m) + at(i)
                                         : at(i + 3 * m) - 3.0L * at(i + 2 * m) + 3.0L * at(i + m) - at(i);
        s += d * d;
    }
    return s;
}

TEST(Dispatch, EveryLevelComputesTheDefinition) {
    std::mt19937_64 gen(12);
    std::normal_distribution<double> g;
    std::vector<double> u(5000);
    double w = 0.0;
    for (double& x : u) x = (w += g(gen));  // a random walk: the phase of white rate noise
    const std::vector<std::int64_t> m = {1, 3, 8, 37};
    for (SimdLevel level : levels_here()) {
        const auto k = allanins::detail::group_kernels_for(level);
        for (int order : {2, 3}) {
            // lengths with and without a remainder after the vector loop (2 x 8 lanes at most)
            for (std::int64_t len : {1, 15, 16, 17, 1000, 4096 - 3}) {
                std::vector<double> four(4, 0.5), one(1, 0.25);  // the kernels add to what is there
                k.g4[order - 2](u.data(), len, m.data(), four.data());
                for (int q = 0; q < 4; ++q) {
                    const double ref = static_cast<double>(direct(u, order, len, m[static_cast<std::size_t>(q)]));
                    EXPECT_NEAR(four[static_cast<std::size_t>(q)] - 0.5, ref, 1e-13 * ref)
                        << allanins::name(level) << " order " << order << " len " << len << " m " << m[static_cast<std::size_t>(q)];
                }
                k.g1[order - 2](u.data(), len, &m[3], one.data());
                const double ref = static_cast<double>(direct(u, order, len, m[3]));
                EXPECT_NEAR(one[0] - 0.25, ref, 1e-13 * ref) << allanins::name(level) << " G = 1";
            }
        }
    }
}

TEST(Dispatch, TheCapIsReadAndABadOneIsRefused) {
    const char* before = std::getenv("ALLANINS_ISA");
    const std::string saved = before ? before : "";
    ::setenv("ALLANINS_ISA", "baseline", 1);
    EXPECT_EQ(allanins::detail::simd_level_cap(), SimdLevel::baseline);
    EXPECT_EQ(allanins::detail::simd_level_select(), SimdLevel::baseline);
    ::setenv("ALLANINS_ISA", "avx2", 1);
    EXPECT_EQ(allanins::detail::simd_level_cap(), SimdLevel::avx2);
    ::setenv("ALLANINS_ISA", "", 1);
    EXPECT_EQ(allanins::detail::simd_level_select(), allanins::detail::simd_level_supported());
    ::setenv("ALLANINS_ISA", "sse9", 1);
    EXPECT_THROW_NAMING([] { allanins::detail::simd_level_cap(); }, "ALLANINS_ISA", "sse9");
    if (before)
        ::setenv("ALLANINS_ISA", saved.c_str(), 1);
    else
        ::unsetenv("ALLANINS_ISA");
}

TEST(Dispatch, TheLevelInUseHonoursTheEnvironment) {
    // ctest runs this program once per level with ALLANINS_ISA set (tests/CMakeLists.txt)
    const SimdLevel used = allanins::simd_level();
    EXPECT_LE(static_cast<int>(used), static_cast<int>(allanins::detail::simd_level_supported()));
    if (const char* cap = std::getenv("ALLANINS_ISA"); cap && *cap) {
        const std::string c = cap;
        const int want = c == "baseline" ? 0 : c == "avx2" ? 1 : 2;
        EXPECT_LE(static_cast<int>(used), want) << "ALLANINS_ISA=" << c;
        if (want <= static_cast<int>(allanins::detail::simd_level_supported())) {
            EXPECT_EQ(static_cast<int>(used), want) << "ALLANINS_ISA=" << c;
        }
    }
    std::printf("kernels in use: %s\n", allanins::name(used));
}

}  // namespace
