#pragma once
// The definitions of confidence.hpp that are not templates: included by that header in the header-only
// mode (ALLANINS_HEADER_ONLY), compiled once into liballanins otherwise (src/confidence.cpp).

#include "allanins/confidence.hpp"
#include "allanins/detail/allan_kernels.hpp"
#include "allanins/detail/chi2.hpp"
#include "allanins/detail/edf.hpp"

namespace allanins {

ALLANINS_INLINE double edf(Statistic s, int alpha, std::int64_t m, std::int64_t n_phase) {
    ALLANINS_CHECK(alpha <= 2 && alpha >= min_alpha(s), "noise exponent alpha = ", alpha, " is outside [",
                   min_alpha(s), ", 2] for ", name(s));
    ALLANINS_CHECK(m >= 1 && number_of_terms(s, n_phase, m) >= 1, "averaging factor m = ", m,
                   " has no term for ", n_phase, " phase points (", name(s), ")");
    const bool overlapping = s == Statistic::oadev || s == Statistic::mdev || s == Statistic::tdev ||
                             s == Statistic::ohdev;
    const bool modified = s == Statistic::mdev || s == Statistic::tdev;
    const double v = detail::edf_greenhall(alpha, difference_order(s), m, n_phase, overlapping, modified);
    ALLANINS_ASSERT(std::isfinite(v) && v > 0.0);
    return v;
}

ALLANINS_INLINE void chi2_interval(double dev, double edf, double cl, double& lo, double& hi) {
    ALLANINS_CHECK(cl > 0.0 && cl < 1.0, "the confidence level must be in (0, 1), got ", cl);
    ALLANINS_CHECK(edf > 0.0 && std::isfinite(edf), "the degrees of freedom must be positive, got ", edf);
    lo = dev * std::sqrt(edf / detail::chi2_quantile(0.5 * (1.0 + cl), edf));
    hi = dev * std::sqrt(edf / detail::chi2_quantile(0.5 * (1.0 - cl), edf));
}

namespace detail {
ALLANINS_INLINE int noise_id_acf(const double* src, std::size_t n_phase, std::int64_t m, int dmax) {
    const auto step = static_cast<std::size_t>(m);
    const std::size_t n_dec = (n_phase + step - 1) / step;
    const std::size_t n0 = std::min(n_dec, kAcfMaxPoints);
    // one scratch per thread, kept between calls: a fresh block would be faulted in page by page every
    // time, which cost more than the identification itself
    thread_local PhaseRecord buf;
    if (buf.size() < 2 * n0) buf.resize(2 * n0);
    double* x = buf.data();
    double* y = x + n0;
    if (step >= 8) {
        // every point on its own cache line: ask for the lines ahead, so that many misses overlap
        constexpr std::size_t kAhead = 32;
        const std::size_t lead = std::min(n0, kAhead);
        for (std::size_t j = 0; j < lead; ++j) x[j] = src[j * step];
        for (std::size_t j = lead; j < n0; ++j) {
#if defined(__GNUC__)
            if (j + kAhead < n0) __builtin_prefetch(src + (j + kAhead) * step);
#endif
            x[j] = src[j * step];
        }
    } else {
        for (std::size_t i = 0, j = 0; j < n0; i += step, ++j) x[j] = src[i];
    }
    const GroupKernels& kernel = group_kernels();
    auto n = static_cast<Eigen::Index>(n0);
    // the least-squares quadratic in t = (j - half) / half, on [-1, 1]: there the odd power sums vanish
    // and the even ones have closed forms, so the normal equations split into c1 = b1 / s2 and a 2 x 2
    // system for c0 and c2
    double rho = 0.0;
    {
        const double nd = static_cast<double>(n);
        const double half = 0.5 * (nd - 1.0), inv = 1.0 / half;
        double b[3], c[3] = {0.0, 0.0, 0.0}, sums[3];
        if (n >= 3) {
            kernel.moments(x, n, half, inv, b);
            const double q2 = nd * (nd * nd - 1.0) / 12.0;  // sum of (j - half)^2
            const double q4 = nd * (nd * nd - 1.0) * (3.0 * nd * nd - 7.0) / 240.0;  // of (j - half)^4
            const double s0 = nd, s2 = q2 * inv * inv, s4 = q4 * inv * inv * inv * inv;
            const double det = s0 * s4 - s2 * s2;
            c[0] = (s4 * b[0] - s2 * b[2]) / det;
            c[1] = b[1] / s2;
            c[2] = (s0 * b[2] - s2 * b[0]) / det;
        }
        kernel.residual(x, n, n >= 2 ? half : 0.0, n >= 2 ? inv : 0.0, c, y, sums);
        std::swap(x, y);
        // about the residuals' own mean mu (zero but for rounding):
        // sum (e - mu)^2 = S2 - S1 mu, sum (e_j - mu)(e_j+1 - mu) = P - mu (2 S1 - e_0 - e_n-1) + (n - 1) mu^2
        const double mu = n >= 1 ? sums[0] / nd : 0.0;
        const double den = sums[1] - sums[0] * mu;
        const double num = n >= 2 ? sums[2] - mu * (2.0 * sums[0] - x[0] - x[n - 1]) + (nd - 1.0) * mu * mu : 0.0;
        const double r1 = n >= 2 && den > 0.0 ? num / den : 0.0;
        rho = r1 / (1.0 + r1);
    }
    for (int d = 0;; ++d) {
        if (rho < 0.25 || d >= dmax) return 2 - 2 * d - static_cast<int>(std::lround(2.0 * rho));
        // the first differences, about their mean (x_n-1 - x_0) / (n - 1)
        double sums[2];
        const double mu = n >= 2 ? (x[n - 1] - x[0]) / static_cast<double>(n - 1) : 0.0;
        kernel.difference(x, n, mu, y, sums);
        std::swap(x, y);
        --n;
        const double r1 = n >= 2 && sums[0] > 0.0 ? sums[1] / sums[0] : 0.0;
        rho = r1 / (1.0 + r1);
    }
}
}  // namespace detail

namespace detail {
ALLANINS_INLINE std::vector<double> rn_prefix(const double* u, Eigen::Index nx) {
    std::vector<double> sums;
    if (nx <= kRnExactPoints) return sums;
    constexpr Eigen::Index kBlock = kRnPrefixBlock;
    const Eigen::Index blocks = nx / kBlock;
    sums.resize(static_cast<std::size_t>(blocks + 1));
    sums[0] = 0.0;
    // the blocks' own sums (a pass over the record, on two threads for a long one), then their running sum
#if defined(_OPENMP)
#pragma omp parallel for schedule(static) if (static_cast<double>(nx) >= kParallelWork / 16)
#endif
    for (Eigen::Index k = 0; k < blocks; ++k)
        sums[static_cast<std::size_t>(k + 1)] = Eigen::Map<const Eigen::VectorXd>(u + k * kBlock, kBlock).sum();
    double s = 0.0, c = 0.0;
    for (Eigen::Index k = 1; k <= blocks; ++k) {
        kahan_add(s, c, sums[static_cast<std::size_t>(k)]);
        sums[static_cast<std::size_t>(k)] = s - c;
    }
    return sums;
}

ALLANINS_INLINE double rn_modified_variance(const double* u, Eigen::Index nx, std::int64_t m,
                                            const std::vector<double>& prefix) {
    const Eigen::Index mm = static_cast<Eigen::Index>(m);
    const Eigen::Index n_mod = nx - 3 * mm + 1;
    const double md = static_cast<double>(m);
    if (nx <= kRnExactPoints || prefix.empty())
        return sum_sq_mod(u, nx, mm) / (2.0 * md * md * md * md * static_cast<double>(n_mod));
    ALLANINS_ASSERT(static_cast<Eigen::Index>(prefix.size()) == nx / kRnPrefixBlock + 1);
    auto running = [u, &prefix](Eigen::Index p) {  // sum_{i < p} u[i]
        const Eigen::Index k = p / kRnPrefixBlock;
        double v = prefix[static_cast<std::size_t>(k)];
        for (Eigen::Index i = k * kRnPrefixBlock; i < p; ++i) v += u[i];
        return v;
    };
    const Eigen::Index b = std::max<Eigen::Index>(1, mm / kRnWindowsPerFactor);
    double sum = 0.0;
    Eigen::Index count = 0;
    for (Eigen::Index j = 0; j < n_mod; j += b, ++count) {
        // the window sum s_j of the second differences, from four running sums
        const double s = (running(j + 3 * mm) - running(j)) - 3.0 * (running(j + 2 * mm) - running(j + mm));
        sum += s * s;
    }
    return sum / (2.0 * md * md * md * md * static_cast<double>(count));
}
}  // namespace detail

namespace detail {
ALLANINS_INLINE double b1_theory(double N, int mu) {
    if (mu == 0) return N * std::log(N) / (2.0 * (N - 1.0) * std::log(2.0));
    return N * (1.0 - std::pow(N, mu)) / (2.0 * (N - 1.0) * (1.0 - std::pow(2.0, mu)));
}
}  // namespace detail

namespace detail {
ALLANINS_INLINE int noise_id_rn(double mvar, double ovar, std::int64_t m) {
    const double md = static_cast<double>(m);
    const double rn = mvar / ovar;
    const double pi = units::pi;
    const double r_white = 1.0 / md;
    const double r_flicker = (3.0 * std::log(256.0 / 27.0) / (8.0 * pi * pi)) /
                             ((1.038 + 3.0 * std::log(pi * md)) / (4.0 * pi * pi));
    // A ratio nearer white frequency noise's (about 1/2) than flicker phase's overrides B1: with a handful of
    // averages B1 scatters widely, R(n) (an overlapping estimate) much less.
    if (rn > std::sqrt(r_flicker * 0.5)) return 0;
    return rn > std::sqrt(r_white * r_flicker) ? 1 : 2;
}
}  // namespace detail

ALLANINS_INLINE ConfidenceResult confidence(const AllanResult& r, const Eigen::Ref<const Eigen::MatrixXi>& alpha,
                                   double cl) {
    const Eigen::Index M = r.dev.rows(), C = r.dev.cols();
    ALLANINS_CHECK((alpha.rows() == M || alpha.rows() == 1) && (alpha.cols() == C || alpha.cols() == 1),
                   "alpha is ", alpha.rows(), " x ", alpha.cols(), ", the result ", M, " x ", C);
    ALLANINS_CHECK(cl > 0.0 && cl < 1.0, "the confidence level must be in (0, 1), got ", cl);
    ConfidenceResult out;
    out.confidence = cl;
    out.edf.resize(M, C);
    out.dev_lo.resize(M, C);
    out.dev_hi.resize(M, C);
    out.alpha.resize(M, C);
    for (Eigen::Index c = 0; c < C; ++c)
        for (Eigen::Index k = 0; k < M; ++k) {
            const int a = alpha(alpha.rows() == 1 ? 0 : k, alpha.cols() == 1 ? 0 : c);
            out.alpha(k, c) = a;
            out.edf(k, c) = edf(r.statistic, a, r.m[static_cast<std::size_t>(k)], r.n_phase);
            chi2_interval(r.dev(k, c), out.edf(k, c), cl, out.dev_lo(k, c), out.dev_hi(k, c));
        }
    return out;
}

namespace detail {
ALLANINS_INLINE void identify_from_phase(const AllanResult& r, PhaseView u, Eigen::Index c, Eigen::MatrixXi& alpha) {
    const Eigen::Index M = r.dev.rows();
    const Statistic s = r.statistic;
    const auto nx = static_cast<std::int64_t>(u.size());
    // at most kAcfMaxPoints decimated points per tau, read with a stride of m and worked over a few
    // times in cache. On two threads when the taus together read enough of them, or when the record is
    // long enough for its sweep to have used two threads (M x nx operations): the threads are then awake.
    double work = 0.0;
    for (Eigen::Index k = 0; k < M; ++k)
        work += 12.0 * static_cast<double>(std::min<std::int64_t>(r.n_phase / r.m[static_cast<std::size_t>(k)] + 1,
                                                                 static_cast<std::int64_t>(kAcfMaxPoints)));
    work = std::max(work, static_cast<double>(M) * static_cast<double>(nx));
    std::vector<B1Step> b1(static_cast<std::size_t>(M));
#if defined(_OPENMP)
#pragma omp parallel for schedule(dynamic, 1) if (work >= kParallelWork)
#endif
    for (Eigen::Index k = 0; k < M; ++k) {
        const std::int64_t m = r.m[static_cast<std::size_t>(k)];
        // -100 marks "too short": resolved below from the previous tau
        const double hint = s == Statistic::oadev ? r.dev(k, c) * r.dev(k, c) : -1.0;
        if ((nx + m - 1) / m >= kAcfMinPoints) {
            b1[static_cast<std::size_t>(k)].alpha = noise_id_acf(u, m, difference_order(s));
        } else {
            b1[static_cast<std::size_t>(k)] =
                noise_id_b1_ratio(u, m, -100, s != Statistic::adev && s != Statistic::hdev, hint);
        }
    }
    // R(n) where B1 points at phase noise, at a few large m: for a long record all of them from one
    // pass that takes running sums of the phase (rn_prefix), for a short one a modified Allan sum each
    bool any_rn = false;
    for (const B1Step& b : b1) any_rn = any_rn || b.need_rn;
    if (any_rn) {
        const auto n_points = static_cast<Eigen::Index>(nx);
        const std::vector<double> prefix = rn_prefix(u.data(), n_points);
#if defined(_OPENMP)
#pragma omp parallel for schedule(dynamic, 1) if (prefix.empty() && work >= kParallelWork)
#endif
        for (Eigen::Index k = 0; k < M; ++k) {
            B1Step& b = b1[static_cast<std::size_t>(k)];
            if (!b.need_rn) continue;
            const std::int64_t m = r.m[static_cast<std::size_t>(k)];
            b.alpha = noise_id_rn(rn_modified_variance(u.data(), n_points, m, prefix), b.ovar, m);
        }
    }
    for (Eigen::Index k = 0; k < M; ++k) {
        const int a = b1[static_cast<std::size_t>(k)].alpha;
        alpha(k, c) = a == -100 ? -100 : std::clamp(a, min_alpha(s), 2);  // as identify_noise() clamps
    }
    int prev = 0;
    for (Eigen::Index k = 0; k < M; ++k) {
        if (alpha(k, c) < min_alpha(s)) alpha(k, c) = prev;
        prev = alpha(k, c);
    }
}
}  // namespace detail

ALLANINS_INLINE DeviationWithConfidence deviation_with_confidence_in_place(Statistic s, double* buffer,
                                                                           Eigen::Index n_samples, double rate,
                                                                           DataType type, const TauSpec& taus,
                                                                           double cl) {
    ALLANINS_CHECK(cl > 0.0 && cl < 1.0, "the confidence level must be in (0, 1), got ", cl);
    ALLANINS_CHECK(buffer != nullptr, "the buffer is null");
    detail::DeviationPlan plan = detail::plan_deviation(s, static_cast<std::int64_t>(n_samples), 1, rate, type, taus);
    const AllanResult& r = plan.result;
    Eigen::MatrixXi alpha(r.dev.rows(), 1);
    const detail::PhaseView u = detail::phase_in_place(buffer, n_samples, type, rate);
    detail::deviation_from_phase(plan, u, 0);
    detail::identify_from_phase(r, u, 0, alpha);
    DeviationWithConfidence out;
    out.confidence = confidence(r, alpha, cl);
    out.result = std::move(plan.result);
    return out;
}

}  // namespace allanins
