#pragma once
// The definitions of allan.hpp that are not templates, and its explicit instantiations for double and
// float: included by that header in the header-only mode (ALLANINS_HEADER_ONLY), compiled once into
// liballanins otherwise (src/allan.cpp).

#include "allanins/allan.hpp"
#include "allanins/detail/allan_kernels.hpp"

namespace allanins {

namespace detail {
ALLANINS_INLINE double overlapping_allan_sum(const double* u, Eigen::Index n, Eigen::Index m) {
    return sum_sq_diff2(u, n, m, 1);
}
ALLANINS_INLINE double modified_allan_sum(const double* u, Eigen::Index nx, Eigen::Index m) {
    return sum_sq_mod(u, nx, m);
}
}  // namespace detail

namespace detail {
ALLANINS_INLINE double statistic_value(Statistic st, const PhaseRecord& u, std::int64_t m, std::int64_t n,
                              double tau0) {
    const double* p = u.data();
    const auto nx = static_cast<Eigen::Index>(u.size());
    const double md = static_cast<double>(m), nd = static_cast<double>(n);
    switch (st) {
        case Statistic::oadev: return std::sqrt(sum_sq_diff2(p, n, m, 1) / (2.0 * md * md * nd));
        case Statistic::adev: return std::sqrt(sum_sq_diff2(p, n, m, m) / (2.0 * md * md * nd));
        case Statistic::ohdev: return std::sqrt(sum_sq_diff3(p, n, m, 1) / (6.0 * md * md * nd));
        case Statistic::hdev: return std::sqrt(sum_sq_diff3(p, n, m, m) / (6.0 * md * md * nd));
        case Statistic::mdev:
        case Statistic::tdev: {
            const double mod = std::sqrt(sum_sq_mod(p, nx, m) / (2.0 * md * md * md * md * nd));
            return st == Statistic::mdev ? mod : md * tau0 / std::sqrt(3.0) * mod;
        }
    }
    return std::numeric_limits<double>::quiet_NaN();
}
}  // namespace detail

namespace detail {
ALLANINS_INLINE void deviation_from_phase(DeviationPlan& plan, const PhaseRecord& u, Eigen::Index c) {
    AllanResult& r = plan.result;
    const Statistic s = r.statistic;
    const auto M = static_cast<Eigen::Index>(r.m.size());
    const std::int64_t nx = r.n_phase;
    if (s == Statistic::oadev || s == Statistic::ohdev) {
        // all averaging factors in one cache-blocked sweep
        double* sums = plan.sums.data();
        if (s == Statistic::oadev)
            overlapping_sums<2>(u.data(), nx, r.m, sums);
        else
            overlapping_sums<3>(u.data(), nx, r.m, sums);
        const double norm = s == Statistic::oadev ? 2.0 : 6.0;
        for (Eigen::Index k = 0; k < M; ++k) {
            const double md = static_cast<double>(r.m[static_cast<std::size_t>(k)]);
            r.dev(k, c) = std::sqrt(sums[k] / (norm * md * md * static_cast<double>(r.n(k, c))));
        }
        return;
    }
#if defined(_OPENMP)
#pragma omp parallel for schedule(dynamic, 1) if (plan.work >= kParallelWork)
#endif
    for (Eigen::Index k = 0; k < M; ++k) {
        const std::int64_t m = r.m[static_cast<std::size_t>(k)];
        r.dev(k, c) = statistic_value(s, u, m, r.n(k, c), r.tau0);
    }
}
}  // namespace detail

}  // namespace allanins
