// The run-time dispatch of the Allan kernels (detail/simd.hpp): every level this CPU has computes the
// sums of the definition, and ALLANINS_ISA caps the level or is refused by name.
#include <gtest/gtest.h>

#include <allanins/allan.hpp>
#include <allanins/detail/allan_kernels.hpp>  // the kernels of each level, called directly

#include <cmath>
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
                for (int G = 1; G <= 4; ++G) {
                    std::vector<double> sums(static_cast<std::size_t>(G), 0.5);  // the kernels add to what is there
                    k.g[order - 2][G - 1](u.data(), len, &m[static_cast<std::size_t>(4 - G)], sums.data());
                    for (int q = 0; q < G; ++q) {
                        const std::int64_t mq = m[static_cast<std::size_t>(4 - G + q)];
                        const double ref = static_cast<double>(direct(u, order, len, mq));
                        EXPECT_NEAR(sums[static_cast<std::size_t>(q)] - 0.5, ref, 1e-13 * ref)
                            << allanins::name(level) << " order " << order << " len " << len << " G " << G << " m " << mq;
                    }
                }
            }
        }
    }
}

// The three passes of the lag-1 ACF noise identification, at every level, against long double sums of
// their definitions, for lengths with and without a remainder after the vector loop.
TEST(Dispatch, EveryLevelComputesTheAcfSums) {
    std::mt19937_64 gen(7);
    std::normal_distribution<double> g;
    std::vector<double> x(3000);
    double w = 0.0;
    for (double& v : x) v = (w += g(gen)) + 40.0;
    const double c[3] = {39.0, 2.5, -1.25};
    for (SimdLevel level : levels_here()) {
        const auto k = allanins::detail::group_kernels_for(level);
        for (std::int64_t n : {2, 3, 9, 16, 17, 18, 1001, 3000}) {
            const double half = 0.5 * static_cast<double>(n - 1), inv = 1.0 / half;
            const auto t = [&](std::int64_t j) { return (static_cast<long double>(j) - half) * inv; };
            long double b0 = 0, b1 = 0, b2 = 0, s1 = 0, s2 = 0, p = 0;
            std::vector<long double> e(static_cast<std::size_t>(n));
            for (std::int64_t j = 0; j < n; ++j) {
                const long double xj = x[static_cast<std::size_t>(j)], tj = t(j);
                b0 += xj;
                b1 += xj * tj;
                b2 += xj * tj * tj;
                e[static_cast<std::size_t>(j)] = xj - (c[0] + tj * (c[1] + tj * c[2]));
                s1 += e[static_cast<std::size_t>(j)];
                s2 += e[static_cast<std::size_t>(j)] * e[static_cast<std::size_t>(j)];
                if (j > 0) p += e[static_cast<std::size_t>(j - 1)] * e[static_cast<std::size_t>(j)];
            }
            double mom[3], res[3], dif[2];
            std::vector<double> out(static_cast<std::size_t>(n)), dy(static_cast<std::size_t>(n));
            k.moments(x.data(), n, half, inv, mom);
            k.residual(x.data(), n, half, inv, c, out.data(), res);
            const std::string where = std::string(allanins::name(level)) + " n " + std::to_string(n);
            EXPECT_NEAR(mom[0], static_cast<double>(b0), 1e-12 * std::fabs(static_cast<double>(b0))) << where;
            EXPECT_NEAR(mom[1], static_cast<double>(b1), 1e-11 * static_cast<double>(std::fabs(b0))) << where;
            EXPECT_NEAR(mom[2], static_cast<double>(b2), 1e-12 * static_cast<double>(std::fabs(b0))) << where;
            for (std::int64_t j = 0; j < n; ++j)
                ASSERT_NEAR(out[static_cast<std::size_t>(j)], static_cast<double>(e[static_cast<std::size_t>(j)]), 1e-12)
                    << where << " residual " << j;
            EXPECT_NEAR(res[0], static_cast<double>(s1), 1e-10) << where;
            EXPECT_NEAR(res[1], static_cast<double>(s2), 1e-12 * static_cast<double>(s2)) << where;
            EXPECT_NEAR(res[2], static_cast<double>(p), 1e-12 * static_cast<double>(s2)) << where;
            // first differences of x about a mean mu
            const double mu = 0.125;
            long double d2 = 0, dp = 0;
            for (std::int64_t j = 0; j + 1 < n; ++j) {
                const long double d = static_cast<long double>(x[static_cast<std::size_t>(j + 1)]) - x[static_cast<std::size_t>(j)] - mu;
                d2 += d * d;
                if (j + 2 < n)
                    dp += d * (static_cast<long double>(x[static_cast<std::size_t>(j + 2)]) - x[static_cast<std::size_t>(j + 1)] - mu);
            }
            k.difference(x.data(), n, mu, dy.data(), dif);
            for (std::int64_t j = 0; j + 1 < n; ++j)
                ASSERT_EQ(dy[static_cast<std::size_t>(j)], x[static_cast<std::size_t>(j + 1)] - x[static_cast<std::size_t>(j)]) << where;
            EXPECT_NEAR(dif[0], static_cast<double>(d2), 1e-12 * static_cast<double>(d2)) << where;
            EXPECT_NEAR(dif[1], static_cast<double>(dp), 1e-12 * static_cast<double>(d2)) << where;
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
