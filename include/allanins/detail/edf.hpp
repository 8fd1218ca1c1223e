#pragma once
// Equivalent degrees of freedom of the Allan-family variances for power-law noise, by the algorithm of
// C. A. Greenhall and W. J. Riley, "Uncertainty of stability variances based on finite differences",
// 35th PTTI meeting (2003/2004); the one that NIST SP 1065 (section 5.3) and Stable32 use.
//
// The variance is a mean of squared outputs of a filter applied to phase: d-th difference (d = 2 Allan,
// 3 Hadamard) of phase averaged over F (F = m unmodified, F = 1 modified), outputs taken every m / S
// samples (S = 1 non-overlapping, S = m overlapping). For phase noise with generalized spectrum
// S_x ~ f^(alpha - 2), the generalized autocovariance of the filtered sequence is s_z (eq. 7-9 of the
// paper), and 1/edf = sum over lags of (1 - j/M) s_z(j/S)^2 / (M s_z(0)^2) (eq. 10-13). Long sums
// (J > J_max = 100) use the asymptotic forms of its Tables 1-3.

#include <cmath>
#include <cstdint>
#include <limits>

namespace allanins::detail {

/// s_w(t): the generalized autocovariance kernel of the paper's eq. 7 (power-law phase noise).
inline double greenhall_sw(double t, int alpha) {
    const double a = std::abs(t);
    switch (alpha) {
        case 2: return -a;
        case 1: return a == 0.0 ? 0.0 : t * t * std::log(a);
        case 0: return a * a * a;
        case -1: return a == 0.0 ? 0.0 : t * t * t * t * std::log(a);
        case -2: return a * a * a * a * a;
        case -3: return a == 0.0 ? 0.0 : t * t * t * t * t * t * std::log(a);
        case -4: return a * a * a * a * a * a * a;
        default: return std::numeric_limits<double>::quiet_NaN();
    }
}

/// s_x(t) (eq. 8): the averaging over F samples; F = infinity is the limit s_w(t, alpha + 2).
inline double greenhall_sx(double t, double F, int alpha) {
    if (std::isinf(F)) return greenhall_sw(t, alpha + 2);
    const double h = 1.0 / F;
    return F * F * (2.0 * greenhall_sw(t, alpha) - greenhall_sw(t - h, alpha) - greenhall_sw(t + h, alpha));
}

/// s_z(t) (eq. 9): the d-th difference, d = 1, 2 or 3 (binomial weights).
inline double greenhall_sz(double t, double F, int alpha, int d) {
    switch (d) {
        case 1:
            return 2.0 * greenhall_sx(t, F, alpha) - greenhall_sx(t - 1.0, F, alpha) - greenhall_sx(t + 1.0, F, alpha);
        case 2:
            return 6.0 * greenhall_sx(t, F, alpha) - 4.0 * (greenhall_sx(t - 1.0, F, alpha) + greenhall_sx(t + 1.0, F, alpha)) +
                   greenhall_sx(t - 2.0, F, alpha) + greenhall_sx(t + 2.0, F, alpha);
        case 3:
            return 20.0 * greenhall_sx(t, F, alpha) -
                   15.0 * (greenhall_sx(t - 1.0, F, alpha) + greenhall_sx(t + 1.0, F, alpha)) +
                   6.0 * (greenhall_sx(t - 2.0, F, alpha) + greenhall_sx(t + 2.0, F, alpha)) -
                   (greenhall_sx(t - 3.0, F, alpha) + greenhall_sx(t + 3.0, F, alpha));
        default: return std::numeric_limits<double>::quiet_NaN();
    }
}

/// The basic sum of eq. 10: s_z(0)^2 + (1 - J/M) s_z(J/S)^2 + 2 sum_{j<J} (1 - j/M) s_z(j/S)^2.
inline double greenhall_basic_sum(double J, double M, double S, double F, int alpha, int d) {
    const double s0 = greenhall_sz(0.0, F, alpha, d);
    const double sJ = greenhall_sz(J / S, F, alpha, d);
    double sum = s0 * s0 + (1.0 - J / M) * sJ * sJ;
    for (std::int64_t j = 1; j < static_cast<std::int64_t>(J); ++j) {
        const double s = greenhall_sz(static_cast<double>(j) / S, F, alpha, d);
        sum += 2.0 * (1.0 - static_cast<double>(j) / M) * s * s;
    }
    return sum;
}

// Tables 1-3 of the paper: 1/edf ~ (a0 - a1 / r) / r for long sums. Rows alpha = 2, 1, 0, ..., -4;
// columns d = 1, 2, 3; zero where the combination is not allowed (alpha + 2d <= 1).
struct GreenhallPair {
    double a0, a1;
};
inline GreenhallPair greenhall_table1(int alpha, int d) {  // modified variances
    static const GreenhallPair t[7][3] = {
        {{2.0 / 3.0, 1.0 / 3.0}, {7.0 / 9.0, 0.5}, {22.0 / 25.0, 2.0 / 3.0}},
        {{0.840, 0.345}, {0.997, 0.616}, {1.141, 0.843}},
        {{1.079, 0.368}, {1.033, 0.607}, {1.184, 0.848}},
        {{0, 0}, {1.048, 0.534}, {1.180, 0.816}},
        {{0, 0}, {1.302, 0.535}, {1.175, 0.777}},
        {{0, 0}, {0, 0}, {1.194, 0.703}},
        {{0, 0}, {0, 0}, {1.489, 0.702}}};
    return t[2 - alpha][d - 1];
}
inline GreenhallPair greenhall_table2(int alpha, int d) {  // unmodified variances
    static const GreenhallPair t[7][3] = {
        {{1.5, 0.5}, {35.0 / 18.0, 1.0}, {231.0 / 100.0, 1.5}},
        {{78.6, 25.2}, {790.0, 410.0}, {9950.0, 6520.0}},
        {{2.0 / 3.0, 1.0 / 6.0}, {2.0 / 3.0, 1.0 / 3.0}, {7.0 / 9.0, 0.5}},
        {{0, 0}, {0.852, 0.375}, {0.997, 0.617}},
        {{0, 0}, {1.079, 0.368}, {1.033, 0.607}},
        {{0, 0}, {0, 0}, {1.053, 0.553}},
        {{0, 0}, {0, 0}, {1.302, 0.535}}};
    return t[2 - alpha][d - 1];
}
inline GreenhallPair greenhall_table3(int d) {  // alpha = 1, unmodified: s_z(0) ~ b0 + b1 ln m
    static const GreenhallPair t[3] = {{6.0, 4.0}, {15.23, 12.0}, {47.8, 40.0}};
    return t[d - 1];
}

inline double binomial(int n, int k) {
    double r = 1.0;
    for (int i = 1; i <= k; ++i) r *= static_cast<double>(n - k + i) / i;
    return r;
}

/// @brief Greenhall-Riley EDF.
/// @param alpha       power-law exponent of the frequency noise (S_y ~ f^alpha), -4..2, alpha + 2d > 1
/// @param d           order of the phase difference (2 Allan / modified Allan, 3 Hadamard)
/// @param m           averaging factor
/// @param n_phase     number of phase points
/// @param overlapping estimator stride tau0 (true) or tau (false)
/// @param modified    modified variance (phase averaged over m samples)
/// @return the EDF (> 0), or NaN when the combination is outside the algorithm or no term exists.
inline double edf_greenhall(int alpha, int d, std::int64_t m, std::int64_t n_phase, bool overlapping, bool modified) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    if (alpha > 2 || alpha < -4 || d < 1 || d > 3 || alpha + 2 * d <= 1 || m < 1) return nan;
    const double md = static_cast<double>(m);
    const double F = modified ? 1.0 : md;
    const double S = overlapping ? md : 1.0;
    const double L = md / F + md * d;
    const double M = 1.0 + std::floor(S * (static_cast<double>(n_phase) - L) / md);
    if (M < 1.0) return nan;
    const double J = std::min(M, (d + 1) * S);
    const double J_max = 100.0;
    const double r = M / S;
    double inv;
    if (modified) {  // case 1: modified variances, every alpha
        if (J <= J_max) {
            const double s0 = greenhall_sz(0.0, 1.0, alpha, d);
            inv = greenhall_basic_sum(J, M, S, 1.0, alpha, d) / (s0 * s0 * M);
        } else if (r > d + 1) {
            const auto t = greenhall_table1(alpha, d);
            inv = (t.a0 - t.a1 / r) / r;
        } else {
            const double s0 = greenhall_sz(0.0, 1.0, alpha, d);
            inv = greenhall_basic_sum(J_max, J_max, J_max / r, 1.0, alpha, d) / (s0 * s0 * J_max);
        }
    } else if (alpha <= 0) {  // case 2: unmodified, alpha <= 0
        if (J <= J_max) {
            const double Fp = md * (d + 1) <= J_max ? md : std::numeric_limits<double>::infinity();
            const double s0 = greenhall_sz(0.0, Fp, alpha, d);
            inv = greenhall_basic_sum(J, M, S, Fp, alpha, d) / (s0 * s0 * M);
        } else if (r > d + 1) {
            const auto t = greenhall_table2(alpha, d);
            inv = (t.a0 - t.a1 / r) / r;
        } else {
            const double inf = std::numeric_limits<double>::infinity();
            const double s0 = greenhall_sz(0.0, inf, alpha, d);
            inv = greenhall_basic_sum(J_max, J_max, J_max / r, inf, alpha, d) / (s0 * s0 * J_max);
        }
    } else if (alpha == 1) {  // case 3: unmodified, flicker phase
        if (J <= J_max) {
            const double s0 = greenhall_sz(0.0, md, 1, d);
            inv = greenhall_basic_sum(J, M, S, md, 1, d) / (s0 * s0 * M);
        } else if (r > d + 1) {
            const auto t = greenhall_table2(1, d);
            const auto b = greenhall_table3(d);
            const double s0 = b.a0 + b.a1 * std::log(md);
            inv = (t.a0 - t.a1 / r) / (s0 * s0 * r);
        } else {
            const auto b = greenhall_table3(d);
            const double s0 = b.a0 + b.a1 * std::log(md);
            const double mp = J_max / r;
            inv = greenhall_basic_sum(J_max, J_max, mp, mp, 1, d) / (s0 * s0 * J_max);
        }
    } else {  // case 4: unmodified, white phase
        if (std::ceil(r) <= d) {
            // short record: the basic sum (s_w = -|t| needs no limit). Its J = M terms grow with m, and
            // at a given r = M / S the result is exactly proportional to m (white phase noise has no
            // other scale): beyond J_max it is evaluated at m' = J_max / (d + 1), the same r, and
            // scaled by m / m'. (2^40-sized m took hours; found by tests/fuzz/fuzz_core.py.)
            const double s0 = greenhall_sz(0.0, md, 2, d);
            if (J <= J_max) {
                inv = greenhall_basic_sum(J, M, S, md, 2, d) / (s0 * s0 * M);
            } else {
                const double mp = std::floor(J_max / (d + 1));
                const double Mp = r * mp;
                const double s0p = greenhall_sz(0.0, mp, 2, d);
                inv = greenhall_basic_sum(std::min(Mp, (d + 1) * mp), Mp, mp, mp, 2, d) / (s0p * s0p * Mp) * (mp / md);
            }
        } else {
            const double a0 = binomial(4 * d, 2 * d) / (binomial(2 * d, d) * binomial(2 * d, d));
            inv = (a0 - 0.5 * d / r) / M;
        }
    }
    if (!(inv > 0.0) || !std::isfinite(inv)) return nan;
    return 1.0 / inv;
}

}  // namespace allanins::detail
