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
ALLANINS_INLINE double lag1_acf(const double* x, Eigen::Index n) {
    if (n < 2) return 0.0;
    Eigen::Map<const Eigen::ArrayXd> v(x, n);
    const double mean = v.mean();
    const double den = (v - mean).square().sum();
    const double num = ((v.head(n - 1) - mean) * (v.tail(n - 1) - mean)).sum();
    return den > 0.0 ? num / den : 0.0;
}
}  // namespace detail

namespace detail {
ALLANINS_INLINE double lag1_acf(const std::vector<double>& x) {
    return lag1_acf(x.data(), static_cast<Eigen::Index>(x.size()));
}
}  // namespace detail

namespace detail {
ALLANINS_INLINE void remove_quadratic(double* x, Eigen::Index n) {
    if (n < 3) return;
    const double nd = static_cast<double>(n);
    const double half = 0.5 * (nd - 1.0), inv = 1.0 / half;
    // sum over i of (i - half)^2 and (i - half)^4, i = 0..n-1
    const double q2 = nd * (nd * nd - 1.0) / 12.0;
    const double q4 = nd * (nd * nd - 1.0) * (3.0 * nd * nd - 7.0) / 240.0;
    const double s0 = nd, s2 = q2 * inv * inv, s4 = q4 * inv * inv * inv * inv;
    Eigen::Map<Eigen::ArrayXd> v(x, n);
    const auto t = (Eigen::ArrayXd::LinSpaced(n, 0.0, nd - 1.0) - half) * inv;
    const double b0 = v.sum(), b1 = (v * t).sum(), b2 = (v * t.square()).sum();
    const double det = s0 * s4 - s2 * s2;
    const double c0 = (s4 * b0 - s2 * b2) / det, c1 = b1 / s2, c2 = (s0 * b2 - s2 * b0) / det;
    v -= c0 + t * (c1 + t * c2);
}
}  // namespace detail

namespace detail {
ALLANINS_INLINE void remove_quadratic(std::vector<double>& x) { remove_quadratic(x.data(), static_cast<Eigen::Index>(x.size())); }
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
    const double pi = 3.14159265358979323846;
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
    // at most kAcfMaxPoints decimated points per tau, read with a stride of m and worked over several
    // times in cache: about 3 ns a point, 12 of kParallelWork's units. On two threads when the taus
    // together read enough of them.
    double work = 0.0;
    for (Eigen::Index k = 0; k < M; ++k)
        work += 12.0 * static_cast<double>(std::min<std::int64_t>(r.n_phase / r.m[static_cast<std::size_t>(k)] + 1,
                                                                 static_cast<std::int64_t>(kAcfMaxPoints)));
    std::vector<B1Step> b1(static_cast<std::size_t>(M));
#if defined(_OPENMP)
#pragma omp parallel for schedule(dynamic, 1) if (work >= kParallelWork)
#endif
    for (Eigen::Index k = 0; k < M; ++k) {
        const std::int64_t m = r.m[static_cast<std::size_t>(k)];
        // -100 marks "too short": resolved below from the previous tau
        const double hint = s == Statistic::oadev ? r.dev(k, c) * r.dev(k, c) : -1.0;
        if ((nx + m - 1) / m >= 30) {
            b1[static_cast<std::size_t>(k)].alpha = noise_id_acf(u, m, difference_order(s));
        } else {
            b1[static_cast<std::size_t>(k)] =
                noise_id_b1_ratio(u, m, -100, s != Statistic::adev && s != Statistic::hdev, hint);
        }
    }
    // R(n) where B1 points at phase noise: a modified Allan sum over the record each, a few large m
#if defined(_OPENMP)
#pragma omp parallel for schedule(dynamic, 1) if (work >= kParallelWork)
#endif
    for (Eigen::Index k = 0; k < M; ++k) {
        B1Step& b = b1[static_cast<std::size_t>(k)];
        if (!b.need_rn) continue;
        const std::int64_t m = r.m[static_cast<std::size_t>(k)];
        const double md = static_cast<double>(m);
        const double mvar = sum_sq_mod(u.data(), static_cast<Eigen::Index>(nx), m) /
                            (2.0 * md * md * md * md * static_cast<double>(nx - 3 * m + 1));
        b.alpha = noise_id_rn(mvar, b.ovar, m);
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
