#pragma once
// Chi-squared quantiles for the confidence intervals of confidence.hpp, without Boost.
//
// P(a, x) is the regularized lower incomplete gamma function. It is evaluated by its power series for
// x < a + 1 and by the continued fraction of Q = 1 - P otherwise (modified Lentz), as in Abramowitz &
// Stegun 6.5.29 and 6.5.31. The inverse starts from the Wilson-Hilferty approximation and is polished
// by Halley's method on P(a, x) - p (the density and its derivative are closed forms), which converges
// in a few steps for every a > 0 from 1e-3 to beyond 1e7. A chi-squared variable with nu degrees of
// freedom is 2 Gamma(nu / 2), so its p-quantile is 2 P^-1(nu / 2, p).

#include <algorithm>
#include <cmath>
#include <limits>

#include "allanins/units.hpp"

namespace allanins::detail {

/// Regularized lower incomplete gamma P(a, x), a > 0, x >= 0. Returns the pair (P, Q) through refs so
/// that a value close to 1 keeps its complement's precision.
inline void incomplete_gamma(double a, double x, double& P, double& Q) {
    if (x <= 0.0) {
        P = 0.0;
        Q = 1.0;
        return;
    }
    const double log_pre = a * std::log(x) - x - std::lgamma(a);
    const int max_iter = 100000 + static_cast<int>(20.0 * std::sqrt(a));
    if (x < a + 1.0) {
        // series: P = x^a e^-x / Gamma(a+1) * sum_k x^k / ((a+1)...(a+k))
        double term = 1.0 / a, sum = term, ap = a;
        for (int k = 0; k < max_iter; ++k) {
            ap += 1.0;
            term *= x / ap;
            sum += term;
            if (std::abs(term) < std::abs(sum) * 1e-17) break;
        }
        P = std::exp(log_pre) * sum;
        P = std::min(P, 1.0);
        Q = 1.0 - P;
        return;
    }
    // continued fraction for Q (Lentz)
    const double tiny = 1e-300;
    double b = x + 1.0 - a, c = 1.0 / tiny, d = 1.0 / b, h = d;
    for (int i = 1; i < max_iter; ++i) {
        const double an = -i * (i - a);
        b += 2.0;
        d = an * d + b;
        if (std::abs(d) < tiny) d = tiny;
        c = b + an / c;
        if (std::abs(c) < tiny) c = tiny;
        d = 1.0 / d;
        const double del = d * c;
        h *= del;
        if (std::abs(del - 1.0) < 1e-16) break;
    }
    Q = std::exp(log_pre) * h;
    Q = std::min(Q, 1.0);
    P = 1.0 - Q;
}

/// Regularized lower incomplete gamma P(a, x).
inline double gamma_p(double a, double x) {
    double P, Q;
    incomplete_gamma(a, x, P, Q);
    return P;
}

/// x such that P(a, x) = p, for a > 0 and 0 < p < 1.
inline double gamma_p_inverse(double a, double p) {
    if (p <= 0.0) return 0.0;
    if (p >= 1.0) return std::numeric_limits<double>::infinity();
    // starting point: Wilson-Hilferty for chi-squared with 2a degrees of freedom, halved
    // (normal quantile by Acklam-free rational approximation of A&S 26.2.23, good to 4.5e-4)
    const double pp = p < 0.5 ? p : 1.0 - p;
    const double t = std::sqrt(-2.0 * std::log(pp));
    double z = t - (2.515517 + 0.802853 * t + 0.010328 * t * t) / (1.0 + 1.432788 * t + 0.189269 * t * t +
                                                                    0.001308 * t * t * t);
    if (p < 0.5) z = -z;
    // two Newton steps on Phi(z) = p make z good to about 1e-12, so that for large a the Wilson-Hilferty
    // start is within 1e-6 of the root and one Halley step (cubic convergence) finishes
    for (int it = 0; it < 2; ++it) {
        const double phi = 0.5 * std::erfc(-z / std::sqrt(2.0));
        const double dens = std::exp(-0.5 * z * z) / std::sqrt(2.0 * units::pi);
        if (dens > 0.0) z -= (phi - p) / dens;
    }
    double x;
    if (a > 1.0) {
        const double nu = 2.0 * a, h = 2.0 / (9.0 * nu);
        x = 0.5 * nu * std::pow(std::max(1.0 - h + z * std::sqrt(h), 1e-3), 3);
    } else {
        // small a: invert the leading term of the series, P ~ x^a / Gamma(a + 1), or Q ~ e^-x for large x
        const double tt = 1.0 - a * (0.253 + a * 0.12);
        x = p < tt ? std::pow(p / tt, 1.0 / a) : 1.0 - std::log(1.0 - (p - tt) / (1.0 - tt));
    }
    x = std::max(x, std::numeric_limits<double>::min());
    const double lg = std::lgamma(a);
    for (int it = 0; it < 100; ++it) {
        double P, Q;
        incomplete_gamma(a, x, P, Q);
        // use whichever tail is small, for precision near p -> 1
        const double err = p < 0.5 ? P - p : (1.0 - p) - Q;
        const double dens = std::exp((a - 1.0) * std::log(x) - x - lg);  // dP/dx
        if (dens <= 0.0 || !std::isfinite(dens)) break;
        const double u = err / dens;
        // Halley: x -= u / (1 - u/2 * f''/f'), f''/f' = (a - 1)/x - 1
        const double corr = u / (1.0 - 0.5 * std::min(1.0, u * ((a - 1.0) / x - 1.0)));
        double xn = x - corr;
        if (xn <= 0.0) xn = 0.5 * x;
        // for a > 1, a Halley step from within 1e-6 of the root leaves an error of order 1e-18: done.
        // Each step costs an incomplete gamma, O(sqrt(a)) terms, which for an EDF of 1e6 is thousands.
        if (std::abs(xn - x) <= (a > 1.0 ? 1e-6 : 1e-15) * x) {
            x = xn;
            break;
        }
        x = xn;
    }
    return x;
}

/// p-quantile of the chi-squared distribution with @p nu > 0 degrees of freedom.
inline double chi2_quantile(double p, double nu) { return 2.0 * gamma_p_inverse(0.5 * nu, p); }

/// Chi-squared distribution function with @p nu degrees of freedom at @p x.
inline double chi2_cdf(double x, double nu) { return gamma_p(0.5 * nu, 0.5 * x); }

}  // namespace allanins::detail
