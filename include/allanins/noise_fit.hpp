#pragma once
/// @file
/// @brief The five noise coefficients Q, N, B, K, R of an Allan-variance curve, two ways: the
/// article's reading of slopes, and a weighted non-negative least-squares fit with uncertainties.
///
/// Design note.
/// - Model (IEEE Std 952 annex C; MODEL.md eq. 2), for the (overlapping or not) Allan variance:
///     sigma^2(tau) = 3 Q^2 / tau^2 + N^2 / tau + B^2 (2 ln 2 / pi) + K^2 tau / 3 + R^2 tau^2 / 2.
///   It is linear in the squared coefficients c = (Q^2, N^2, B^2, K^2, R^2), so the fit is a linear
///   least-squares problem with c >= 0 (Lawson and Hanson's NNLS, on columns scaled to unit norm).
/// - Weights. An estimate s^2 of sigma^2 with nu equivalent degrees of freedom has variance
///   2 sigma^4 / nu (chi-squared). The weight of point k is nu_k / (2 m_k^2) with m_k the model value:
///   iteratively reweighted (5 passes, starting from the observed s_k^2), because weights from the
///   observed values would favour the points that happen to fall low and bias every coefficient down.
///   nu_k is the Greenhall-Riley EDF of confidence.hpp, for the noise identified at that tau, except
///   that the noise type is not allowed to get whiter with tau: in a sum of power-law noises the
///   dominant type can only get redder as tau grows, and a whiter identification at the end of the
///   curve (the B1 ratio of a handful of averages, e.g. flicker phase at 7 h on a gyro) would give that
///   point the far larger EDF of phase noise. The intervals themselves keep Stable32's identification.
///   (When ci.alpha is empty, ci.edf is used as given.)
/// - Correlation. Overlapping estimates at neighbouring taus of an octave grid are correlated, which a
///   diagonal weight ignores; the covariance of c from (A' W A)^-1 is then too optimistic. Its entries
///   are inflated per term: by kCorrelationInflation = 2 (variance) for Q and N, and by
///   kLongTauInflation = 3 for B, K and R, whose long-tau points share the slow fluctuations of one
///   record (a flicker record's low-frequency content moves them all together). These are the factors
///   that bring the coverage of the 68 % intervals of N and B to 68 % (58-77 % per channel over 100
///   seeds, tests/python/test_noise.py and bench/README_fit.md) on synthetic records of the MODEL.md sensors. On a denser grid
///   than octave the points are more correlated still: fit an octave-grid result.
/// - Model selection. Terms the data do not support are eliminated one at a time (backward
///   elimination: the fitted term with the smallest c_j / sd(c_j), if below 2, is held at zero and the
///   fit repeated), so that an absent term does not spread its uncertainty over the others. A term
///   must also stay above 2 sd when any single point is left out (a leave-one-out check): the last
///   points of a curve have 1 to 4 degrees of freedom and a skewed distribution that the Gaussian
///   weights understate, and one of them must not make a term "resolved" by itself.
/// - Resolution. A term is resolved when it survives the elimination: c_j > 2 sd(c_j), also with any
///   one point left out. Its value is sqrt(c_j) and its 1-sigma uncertainty sd(c_j) / (2 sqrt(c_j)).
///   (R is a magnitude: the Allan variance does not see the sign of a ramp.) An eliminated term is reported as a
///   one-sided 95 % upper bound: the smaller of sqrt(max(c_j', 0) + 1.645 sd(c_j')), where c_j' and
///   sd(c_j') come from the unconstrained fit of all five terms at the final weights (any of the other
///   unresolved terms could hide it too; used when there are at least five points), and the curve
///   bound min_k sqrt(U_k / a_j(tau_k)), U_k the 95 % chi-squared upper limit of sigma^2 at point k and
///   a_j the term's basis function (the term alone cannot exceed the curve). Its "uncertainty" is
///   sqrt(sd(c_j')), the scale of the coefficient at one standard deviation of its square (the bound
///   itself when the five-term fit is not determined). Nothing is NaN or infinite: a channel with no
///   usable point is rejected with an exception.
/// - Reading slopes (read_slopes): the procedure of the article and of MATLAB's allanvar example.
///   The local slope of log sigma over log tau is taken by central differences. For Q, N, K, R the
///   points whose slope is within kSlopeTolerance (0.1) of -1, -1/2, +1/2, +1 define a line of that
///   slope (intercept: EDF-weighted mean of the log values), read at the article's tau: Q = line(sqrt 3)
///   (Q = sigma tau / sqrt 3), N = line(1 s) (N = sigma sqrt(tau)), K = line(3 s) (K = sigma sqrt(3/tau)),
///   R = line(sqrt 2) (R = sigma sqrt 2 / tau). B = sigma_min / 0.6643 (sqrt(2 ln 2 / pi)). Where no
///   point has the slope, the term is unresolved and the value is the smallest coefficient any point
///   implies: each term alone lies below the curve, so this is an upper bound (in expectation). B is
///   resolved only when the minimum is interior (not the first or last point) with a slope within the
///   tolerance. Only points with at least min_edf (default 5) equivalent degrees of freedom are read:
///   the last points of a curve rest on one or two differences and scatter by factors of 2 or more,
///   which the plain rule (min_edf = 0) reads as slopes and minima. Uncertainties come from the EDF of
///   the best-determined point used, 1/sqrt(2 nu) in relative terms (the points are correlated, so
///   pooling them would overstate the precision).

#include <Eigen/Core>
#include <Eigen/QR>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "allanins/allan.hpp"
#include "allanins/confidence.hpp"
#include "allanins/errors.hpp"
#include "allanins/units.hpp"

namespace allanins {

/// Number of terms of the model.
constexpr int kNoiseTerms = 5;

/// Variance inflation of the fit's covariance for the correlation of overlapping points (design note).
constexpr double kCorrelationInflation = 2.0;

/// Variance inflation of the long-tau terms B, K, R (design note).
constexpr double kLongTauInflation = 3.0;

/// Variance inflation per term (Q, N, B, K, R): kCorrelationInflation for the terms read at short tau,
/// kLongTauInflation for the long-tau terms, whose points share the slow fluctuations of one record.
inline double correlation_inflation(int j) { return j < 2 ? kCorrelationInflation : kLongTauInflation; }

/// Applies correlation_inflation() to a 5 x 5 covariance of the squared coefficients.
inline Eigen::MatrixXd inflate(const Eigen::MatrixXd& cov) {
    Eigen::MatrixXd out = cov;
    for (int a = 0; a < 5; ++a)
        for (int b = 0; b < 5; ++b) out(a, b) *= std::sqrt(correlation_inflation(a) * correlation_inflation(b));
    return out;
}

/// One-sided normal quantile of the upper bounds of unresolved fitted terms (95 %).
constexpr double kUpperBoundZ = 1.6448536269514722;

/// Slope tolerance of read_slopes().
constexpr double kSlopeTolerance = 0.1;

/// Default smallest EDF of a point that read_slopes() reads.
constexpr double kReadMinEdf = 5.0;

/// @brief Coefficients per channel, C x 5 (columns Q, N, B, K, R), SI units of the rate input:
/// Q in unit*s (rad, m/s), N in unit*sqrt(s), B in unit, K in unit/sqrt(s), R in unit/s.
struct NoiseCoefficients {
    Eigen::MatrixXd value;   ///< estimate where resolved, upper bound where not
    Eigen::MatrixXd sigma;   ///< 1-sigma uncertainty (see the design note for unresolved terms)
    Eigen::Matrix<bool, Eigen::Dynamic, Eigen::Dynamic> resolved;  ///< the data determine the term
    Eigen::MatrixXd squared;     ///< fit only: c = value^2 estimate (may be 0), C x 5
    Eigen::MatrixXd squared_sd;  ///< fit only: standard deviation of c, C x 5
    bool fitted = false;     ///< true for fit_noise(), false for read_slopes()
};

/// @brief Options of fit_noise().
struct NoiseFitOptions {
    double tau_min = 0.0;                                    ///< points with tau < tau_min (s) are ignored
    double tau_max = std::numeric_limits<double>::infinity();  ///< points with tau > tau_max (s) are ignored
    int iterations = 5;                                      ///< reweighting passes (>= 1)
};

/// Basis function of term @p j at averaging time @p tau (s): the Allan variance of a unit coefficient.
inline double noise_basis(int j, double tau) {
    switch (j) {
        case 0: return 3.0 / (tau * tau);
        case 1: return 1.0 / tau;
        case 2: return 2.0 * std::log(2.0) / 3.14159265358979323846;
        case 3: return tau / 3.0;
        case 4: return 0.5 * tau * tau;
        default: return std::numeric_limits<double>::quiet_NaN();
    }
}

/// Allan deviation of the model with coefficients @p q (Q, N, B, K, R) at @p tau (s).
inline double noise_model_dev(const Eigen::Matrix<double, 5, 1>& q, double tau) {
    double v = 0.0;
    for (int j = 0; j < kNoiseTerms; ++j) v += q[j] * q[j] * noise_basis(j, tau);
    return std::sqrt(v);
}

namespace detail {

/// Lawson-Hanson NNLS: min |A x - b| subject to x >= 0; A is n x p with p small. Returns x and the
/// passive (free) set.
inline Eigen::VectorXd nnls(const Eigen::MatrixXd& A, const Eigen::VectorXd& b, std::vector<bool>& passive,
                            const std::vector<bool>& allowed) {
    const Eigen::Index p = A.cols();
    Eigen::VectorXd x = Eigen::VectorXd::Zero(p);
    passive.assign(static_cast<std::size_t>(p), false);
    auto solve_passive = [&](Eigen::VectorXd& z) {
        std::vector<Eigen::Index> idx;
        for (Eigen::Index j = 0; j < p; ++j)
            if (passive[static_cast<std::size_t>(j)]) idx.push_back(j);
        z.setZero(p);
        if (idx.empty()) return;
        Eigen::MatrixXd Ap(A.rows(), static_cast<Eigen::Index>(idx.size()));
        for (std::size_t k = 0; k < idx.size(); ++k) Ap.col(static_cast<Eigen::Index>(k)) = A.col(idx[k]);
        const Eigen::VectorXd zp = Ap.colPivHouseholderQr().solve(b);
        for (std::size_t k = 0; k < idx.size(); ++k) z[idx[k]] = zp[static_cast<Eigen::Index>(k)];
    };
    const double tol = 1e-12 * A.norm() * std::max(1.0, b.norm());
    for (int outer = 0; outer < 3 * p + 10; ++outer) {
        const Eigen::VectorXd w = A.transpose() * (b - A * x);
        Eigen::Index jmax = -1;
        double wmax = tol;
        for (Eigen::Index j = 0; j < p; ++j)
            if (allowed[static_cast<std::size_t>(j)] && !passive[static_cast<std::size_t>(j)] && w[j] > wmax) {
                wmax = w[j];
                jmax = j;
            }
        if (jmax < 0) break;
        passive[static_cast<std::size_t>(jmax)] = true;
        for (int inner = 0; inner < 3 * p + 10; ++inner) {
            Eigen::VectorXd z;
            solve_passive(z);
            bool ok = true;
            for (Eigen::Index j = 0; j < p; ++j)
                if (passive[static_cast<std::size_t>(j)] && z[j] <= 0.0) ok = false;
            if (ok) {
                x = z;
                break;
            }
            double step = 1.0;
            for (Eigen::Index j = 0; j < p; ++j)
                if (passive[static_cast<std::size_t>(j)] && z[j] <= 0.0) step = std::min(step, x[j] / (x[j] - z[j]));
            x += step * (z - x);
            for (Eigen::Index j = 0; j < p; ++j)
                if (passive[static_cast<std::size_t>(j)] && x[j] <= 1e-300 * (1.0 + std::abs(z[j]))) {
                    passive[static_cast<std::size_t>(j)] = false;
                    x[j] = 0.0;
                }
        }
    }
    return x;
}

/// The columns of @p Aw marked in @p free, each scaled to unit norm (a zero column is left as it is):
/// the scaling keeps the least-squares factorisations well conditioned whatever the terms' units.
struct FreeColumns {
    std::vector<Eigen::Index> idx;  ///< which columns of Aw
    Eigen::MatrixXd A;              ///< those columns, scaled
    Eigen::VectorXd scale;          ///< the norms they were divided by

    FreeColumns(const Eigen::MatrixXd& Aw, const std::vector<bool>& free) {
        for (Eigen::Index j = 0; j < Aw.cols(); ++j)
            if (free[static_cast<std::size_t>(j)]) idx.push_back(j);
        const auto q = static_cast<Eigen::Index>(idx.size());
        A.resize(Aw.rows(), q);
        scale.resize(q);
        for (Eigen::Index k = 0; k < q; ++k) {
            A.col(k) = Aw.col(idx[static_cast<std::size_t>(k)]);
            scale[k] = A.col(k).norm() > 0.0 ? A.col(k).norm() : 1.0;
            A.col(k) /= scale[k];
        }
    }
    Eigen::Index size() const { return static_cast<Eigen::Index>(idx.size()); }
};

/// Covariance of the unconstrained weighted LS on the columns in @p free (others held), p x p with
/// zeros elsewhere.
inline Eigen::MatrixXd ls_covariance(const Eigen::MatrixXd& Aw, const std::vector<bool>& free) {
    const Eigen::Index p = Aw.cols();
    Eigen::MatrixXd cov = Eigen::MatrixXd::Zero(p, p);
    const FreeColumns f(Aw, free);
    const Eigen::Index q = f.size();
    if (q == 0) return cov;
    // (Af' Af)^-1 = R^-1 R^-T from the QR factors, without forming the normal matrix
    const Eigen::HouseholderQR<Eigen::MatrixXd> qr(f.A);
    const Eigen::MatrixXd Rm = qr.matrixQR().topRows(q).template triangularView<Eigen::Upper>();
    const Eigen::MatrixXd Rinv = Rm.triangularView<Eigen::Upper>().solve(Eigen::MatrixXd::Identity(q, q));
    const Eigen::MatrixXd inv = Rinv * Rinv.transpose();
    for (Eigen::Index a = 0; a < q; ++a)
        for (Eigen::Index b = 0; b < q; ++b)
            cov(f.idx[static_cast<std::size_t>(a)], f.idx[static_cast<std::size_t>(b)]) =
                inv(a, b) / (f.scale[a] * f.scale[b]);
    return cov;
}

/// Unconstrained weighted LS on the columns in @p free (others zero).
inline Eigen::VectorXd ls_solve(const Eigen::MatrixXd& Aw, const Eigen::VectorXd& bw, const std::vector<bool>& free) {
    Eigen::VectorXd x = Eigen::VectorXd::Zero(Aw.cols());
    const FreeColumns f(Aw, free);
    if (f.size() == 0) return x;
    const Eigen::VectorXd z = f.A.colPivHouseholderQr().solve(bw);
    for (Eigen::Index k = 0; k < f.size(); ++k) x[f.idx[static_cast<std::size_t>(k)]] = z[k] / f.scale[k];
    return x;
}

inline void check_fit_input(const AllanResult& r, const ConfidenceResult& ci) {
    ALLANINS_CHECK(r.statistic == Statistic::oadev || r.statistic == Statistic::adev,
                   "the noise model is that of the Allan variance: give an oadev or adev result, got ", name(r.statistic));
    ALLANINS_CHECK(ci.edf.rows() == r.dev.rows() && ci.edf.cols() == r.dev.cols(), "the confidence result is ",
                   ci.edf.rows(), " x ", ci.edf.cols(), ", the deviation ", r.dev.rows(), " x ", r.dev.cols());
    ALLANINS_CHECK(r.dev.rows() >= 1 && r.dev.cols() >= 1, "the result has no point");
}

}  // namespace detail

/// @brief Weighted non-negative least-squares fit of the five-term model to each channel of @p r
/// (see the design note).
/// @param r   an oadev (preferably, octave grid) or adev result
/// @param ci  its confidence result (for the EDF of each point)
/// @throws invalid_argument for another statistic, mismatched shapes, or a channel with fewer than one
///         usable point in the tau range.
inline NoiseCoefficients fit_noise(const AllanResult& r, const ConfidenceResult& ci, const NoiseFitOptions& opt = {}) {
    detail::check_fit_input(r, ci);
    ALLANINS_CHECK(opt.iterations >= 1, "iterations must be >= 1, got ", opt.iterations);
    const Eigen::Index M = r.dev.rows(), C = r.dev.cols();
    NoiseCoefficients out;
    out.fitted = true;
    out.value.setZero(C, kNoiseTerms);
    out.sigma.setZero(C, kNoiseTerms);
    out.resolved.setConstant(C, kNoiseTerms, false);
    out.squared.setZero(C, kNoiseTerms);
    out.squared_sd.setZero(C, kNoiseTerms);
    for (Eigen::Index c = 0; c < C; ++c) {
        std::vector<Eigen::Index> pts;
        for (Eigen::Index k = 0; k < M; ++k) {
            const double tau = r.taus[k], d = r.dev(k, c), e = ci.edf(k, c);
            if (tau >= opt.tau_min && tau <= opt.tau_max && std::isfinite(d) && d > 0.0 && std::isfinite(e) && e > 0.0)
                pts.push_back(k);
        }
        ALLANINS_CHECK(!pts.empty(), "channel ", c, " has no usable point between tau = ", opt.tau_min, " and ",
                       opt.tau_max, " s");
        const auto n = static_cast<Eigen::Index>(pts.size());
        const bool monotone = ci.alpha.rows() == M && ci.alpha.cols() == C;
        int a_prev = 2;
        Eigen::MatrixXd A(n, kNoiseTerms);
        Eigen::VectorXd s2(n), nu(n);
        for (Eigen::Index i = 0; i < n; ++i) {
            const Eigen::Index k = pts[static_cast<std::size_t>(i)];
            for (int j = 0; j < kNoiseTerms; ++j) A(i, j) = noise_basis(j, r.taus[k]);
            s2[i] = r.dev(k, c) * r.dev(k, c);
            nu[i] = ci.edf(k, c);
            if (monotone) {
                // the noise type may only get redder with tau (see the design note)
                a_prev = std::min(a_prev, ci.alpha(k, c));
                if (a_prev != ci.alpha(k, c)) nu[i] = edf(r.statistic, a_prev, r.m[static_cast<std::size_t>(k)], r.n_phase);
            }
        }
        Eigen::VectorXd model, cvec, bw(n);
        Eigen::MatrixXd Aw(n, kNoiseTerms);
        std::vector<bool> passive;
        // IRLS fit with the terms in `allowed`; leaves cvec, passive, model, and Aw, bw at the final weights
        auto solve = [&](const std::vector<bool>& allowed) {
            model = s2;
            cvec.setZero(kNoiseTerms);
            Eigen::VectorXd colscale(kNoiseTerms);
            for (int it = 0; it < opt.iterations; ++it) {
                for (Eigen::Index i = 0; i < n; ++i) {
                    const double sw = std::sqrt(nu[i] / 2.0) / std::max(model[i], 1e-300);
                    Aw.row(i) = A.row(i) * sw;
                    bw[i] = s2[i] * sw;
                }
                for (int j = 0; j < kNoiseTerms; ++j) {
                    colscale[j] = Aw.col(j).norm();
                    if (!(colscale[j] > 0.0)) colscale[j] = 1.0;
                }
                const Eigen::MatrixXd As = Aw * colscale.cwiseInverse().asDiagonal();
                cvec = detail::nnls(As, bw, passive, allowed).cwiseQuotient(colscale);
                const Eigen::VectorXd next = A * cvec;
                if (!(next.minCoeff() > 0.0)) break;
                model = next;
            }
            for (Eigen::Index i = 0; i < n; ++i) {
                const double sw = std::sqrt(nu[i] / 2.0) / model[i];
                Aw.row(i) = A.row(i) * sw;
                bw[i] = s2[i] * sw;
            }
        };
        // backward elimination: drop the least significant unresolved term and refit, until every
        // fitted term is resolved (c_j > 2 sd(c_j)) or none is left
        std::vector<bool> allowed(kNoiseTerms, true);
        Eigen::MatrixXd cov;
        for (;;) {
            solve(allowed);
            cov = inflate(detail::ls_covariance(Aw, passive));
            int worst = -1;
            double worst_z = 2.0;
            for (int j = 0; j < kNoiseTerms; ++j) {
                if (!allowed[static_cast<std::size_t>(j)]) continue;
                const double sd = std::sqrt(std::max(cov(j, j), 0.0));
                const double z = passive[static_cast<std::size_t>(j)] && sd > 0.0 ? cvec[j] / sd : 0.0;
                if (z <= worst_z) {
                    worst_z = z;
                    worst = j;
                }
            }
            if (worst < 0) {
                // robustness: each fitted term must stay significant when any one point is left out, so
                // that no single few-EDF point at the end of the curve (a chi-squared variable with 1 or 2
                // degrees of freedom is often 3 times its mean) makes a term "resolved"
                Eigen::VectorXd min_z = Eigen::VectorXd::Constant(kNoiseTerms, std::numeric_limits<double>::infinity());
                if (n == 1) min_z.setZero();  // one point cannot tell the terms apart
                for (Eigen::Index k = 0; k < n && n > 1; ++k) {
                    Eigen::MatrixXd Ak(n - 1, kNoiseTerms);
                    Eigen::VectorXd bk(n - 1);
                    Ak << Aw.topRows(k), Aw.bottomRows(n - 1 - k);
                    bk << bw.head(k), bw.tail(n - 1 - k);
                    const Eigen::VectorXd ck = detail::ls_solve(Ak, bk, passive);
                    const Eigen::MatrixXd covk = inflate(detail::ls_covariance(Ak, passive));
                    for (int j = 0; j < kNoiseTerms; ++j) {
                        if (!passive[static_cast<std::size_t>(j)]) continue;
                        const double sd = std::sqrt(std::max(covk(j, j), 0.0));
                        min_z[j] = std::min(min_z[j], sd > 0.0 ? ck[j] / sd : 0.0);
                    }
                }
                for (int j = 0; j < kNoiseTerms; ++j)
                    if (passive[static_cast<std::size_t>(j)] && min_z[j] <= worst_z) {
                        worst_z = min_z[j];
                        worst = j;
                    }
                if (worst < 0) break;
            }
            allowed[static_cast<std::size_t>(worst)] = false;
            bool any = false;
            for (bool v : allowed) any = any || v;
            if (!any) {
                solve(allowed);
                cov = Eigen::MatrixXd::Zero(kNoiseTerms, kNoiseTerms);
                break;
            }
        }
        // bounds for eliminated terms: (1) from the fit where every term is free (the other unresolved
        // terms could hide it as well), when the points determine five terms; (2) from the curve itself:
        // the term alone cannot exceed the 95 % upper confidence limit of sigma^2 at any point
        const std::vector<bool> every(kNoiseTerms, true);
        const Eigen::MatrixXd full_cov = inflate(detail::ls_covariance(Aw, every));
        const Eigen::VectorXd full_c = detail::ls_solve(Aw, bw, every);
        bool full_ok = n >= kNoiseTerms && full_c.allFinite() && full_cov.allFinite();
        Eigen::VectorXd upper(n);
        for (Eigen::Index i = 0; i < n; ++i) {
            // 5 % chi-squared quantile: exact for few degrees of freedom, Wilson-Hilferty (relative error
            // below 1e-3 there) beyond 50, where the exact series would cost milliseconds per channel
            const double h = 2.0 / (9.0 * nu[i]);
            const double q05 = nu[i] > 50.0 ? nu[i] * std::pow(1.0 - h - kUpperBoundZ * std::sqrt(h), 3)
                                            : detail::chi2_quantile(0.05, nu[i]);
            upper[i] = s2[i] * nu[i] / q05;
        }
        for (int j = 0; j < kNoiseTerms; ++j) {
            double sd = std::sqrt(std::max(cov(j, j), 0.0));
            if (!std::isfinite(sd)) sd = 0.0;
            const bool res = passive[static_cast<std::size_t>(j)] && sd > 0.0 && cvec[j] > 2.0 * sd;
            out.resolved(c, j) = res;
            out.squared(c, j) = res ? cvec[j] : 0.0;
            if (res) {
                out.squared_sd(c, j) = sd;
                out.value(c, j) = std::sqrt(cvec[j]);
                out.sigma(c, j) = sd / (2.0 * out.value(c, j));
                continue;
            }
            double bound2 = std::numeric_limits<double>::infinity();
            for (Eigen::Index i = 0; i < n; ++i) bound2 = std::min(bound2, upper[i] / A(i, j));
            double sd_full = std::numeric_limits<double>::quiet_NaN();
            if (full_ok) {
                sd_full = std::sqrt(std::max(full_cov(j, j), 0.0));
                const double fb = std::max(full_c[j], 0.0) + kUpperBoundZ * sd_full;
                if (std::isfinite(fb) && fb > 0.0) bound2 = std::min(bound2, fb);
            }
            out.value(c, j) = std::sqrt(bound2);
            out.squared_sd(c, j) = std::isfinite(sd_full) && sd_full > 0.0 ? sd_full : bound2;
            out.sigma(c, j) = std::sqrt(out.squared_sd(c, j));
        }
    }
    return out;
}

/// @brief The article's reading of the curve's slopes (see the design note), for each channel.
/// @param r   an oadev or adev result (tau grid of at least 3 points)
/// @param ci  its confidence result (for the uncertainties)
/// @param min_edf points with fewer equivalent degrees of freedom are not read (0: every point, the
///        plain article rule)
/// @throws invalid_argument for another statistic, mismatched shapes or fewer than 3 usable points.
inline NoiseCoefficients read_slopes(const AllanResult& r, const ConfidenceResult& ci, double min_edf = kReadMinEdf) {
    detail::check_fit_input(r, ci);
    const Eigen::Index C = r.dev.cols();
    NoiseCoefficients out;
    out.value.setZero(C, kNoiseTerms);
    out.sigma.setZero(C, kNoiseTerms);
    out.resolved.setConstant(C, kNoiseTerms, false);
    out.squared.setZero(C, kNoiseTerms);
    out.squared_sd.setZero(C, kNoiseTerms);
    const double slope_of[kNoiseTerms] = {-1.0, -0.5, 0.0, 0.5, 1.0};
    const double floor_factor = std::sqrt(2.0 * std::log(2.0) / 3.14159265358979323846);  // 0.6643
    for (Eigen::Index c = 0; c < C; ++c) {
        std::vector<Eigen::Index> use;
        for (Eigen::Index k = 0; k < r.dev.rows(); ++k) {
            ALLANINS_CHECK(r.dev(k, c) > 0.0 && std::isfinite(r.dev(k, c)), "channel ", c, " has deviation ",
                           r.dev(k, c), " at tau = ", r.taus[k], " s");
            if (ci.edf(k, c) >= min_edf) use.push_back(k);
        }
        const auto M = static_cast<Eigen::Index>(use.size());
        ALLANINS_CHECK(M >= 3, "reading slopes needs at least 3 taus with edf >= ", min_edf, ", channel ", c,
                       " has ", M);
        Eigen::VectorXd lt(M), ls(M), slope(M), tau(M), dev(M), nu(M);
        for (Eigen::Index i = 0; i < M; ++i) {
            const Eigen::Index k = use[static_cast<std::size_t>(i)];
            tau[i] = r.taus[k];
            dev[i] = r.dev(k, c);
            nu[i] = ci.edf(k, c);
            lt[i] = std::log(tau[i]);
            ls[i] = std::log(dev[i]);
        }
        for (Eigen::Index k = 0; k < M; ++k) {
            const Eigen::Index a = std::max<Eigen::Index>(k - 1, 0), b = std::min<Eigen::Index>(k + 1, M - 1);
            slope[k] = (ls[b] - ls[a]) / (lt[b] - lt[a]);
        }
        for (int j = 0; j < kNoiseTerms; ++j) {
            if (j == 2) {
                Eigen::Index kmin = 0;
                dev.minCoeff(&kmin);
                out.value(c, 2) = dev[kmin] / floor_factor;
                out.sigma(c, 2) = out.value(c, 2) / std::sqrt(2.0 * nu[kmin]);
                out.resolved(c, 2) = kmin > 0 && kmin < M - 1 && std::abs(slope[kmin]) <= kSlopeTolerance;
                continue;
            }
            // log of the coefficient each point implies for term j: X = sigma(tau) * g(tau)
            auto implied = [&](Eigen::Index k) {
                const double t = tau[k];
                switch (j) {
                    case 0: return ls[k] + std::log(t / std::sqrt(3.0));
                    case 1: return ls[k] + 0.5 * std::log(t);
                    case 3: return ls[k] + 0.5 * std::log(3.0 / t);
                    default: return ls[k] + std::log(std::sqrt(2.0) / t);
                }
            };
            double wsum = 0.0, lsum = 0.0, wbest = 0.0;
            for (Eigen::Index k = 0; k < M; ++k)
                if (std::abs(slope[k] - slope_of[j]) <= kSlopeTolerance) {
                    const double w = 2.0 * nu[k];
                    wsum += w;
                    lsum += w * implied(k);
                    wbest = std::max(wbest, w);
                }
            if (wsum > 0.0) {
                out.value(c, j) = std::exp(lsum / wsum);
                out.sigma(c, j) = out.value(c, j) / std::sqrt(wbest);
                out.resolved(c, j) = true;
            } else {
                Eigen::Index kbest = 0;
                double lbest = std::numeric_limits<double>::infinity();
                for (Eigen::Index k = 0; k < M; ++k)
                    if (implied(k) < lbest) {
                        lbest = implied(k);
                        kbest = k;
                    }
                out.value(c, j) = std::exp(lbest);
                out.sigma(c, j) = out.value(c, j) / std::sqrt(2.0 * nu[kbest]);
            }
        }
        for (int j = 0; j < kNoiseTerms; ++j) out.squared(c, j) = out.value(c, j) * out.value(c, j);
    }
    return out;
}

}  // namespace allanins
