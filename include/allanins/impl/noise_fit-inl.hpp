#pragma once
// The definitions of noise_fit.hpp: included by that header in the header-only mode
// (ALLANINS_HEADER_ONLY), compiled once into liballanins otherwise (src/noise_fit.cpp).

#include <tuple>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "allanins/detail/avar_correlation.hpp"
#include "allanins/detail/chi2.hpp"
#include "allanins/noise_fit.hpp"

namespace allanins {

namespace detail {

/// The fitted points of one channel: tau (s), measured Allan variance s2, and v = 2 / nu; for an oadev
/// result also the averaging factors m and, once computed (avar_correlation()), the correlation matrix
/// rho of the estimates, which makes irls() a generalized least-squares fit (design note).
struct FitPoints {
    std::vector<double> tau, s2, v;
    std::vector<double> m;  ///< averaging factors (oadev only; empty otherwise)
    Eigen::MatrixXd rho;    ///< correlation of the estimates, size() x size(); empty: independent points
    int size() const { return static_cast<int>(tau.size()); }
};


/// A shaped column of the design: a Gauss-Markov process or sinusoid of shape p, or the output filter's
/// correction -3 / tau^2 (no shape; design note "The sensor-filter region").
struct Shape {
    ComponentKind kind;
    double p;  ///< T (s) or f (Hz)
    bool filter = false;
};

/// Whether column @p j of a design over @p shapes is a one-parameter term (a power term, or the filter's
/// correction) rather than a component with a weight and a shape.
inline bool is_power_column(Eigen::Index j, const std::vector<Shape>& shapes) {
    return j < kNoiseTerms || shapes[static_cast<std::size_t>(j - kNoiseTerms)].filter;
}

inline double shaped_basis(const Shape& s, double tau) {
    if (s.filter) return -noise_basis(0, tau);
    return s.kind == ComponentKind::gauss_markov ? gauss_markov_avar(tau, s.p) : sinusoid_avar(tau, s.p);
}

/// Basis j of the design (0..4 power terms, then the shapes) at tau.
inline double design_basis(int j, double tau, const std::vector<Shape>& shapes) {
    return j < kNoiseTerms ? noise_basis(j, tau) : shaped_basis(shapes[static_cast<std::size_t>(j - kNoiseTerms)], tau);
}

/// Lawson-Hanson NNLS on the normal equations: min x' G x - 2 h' x subject to x >= 0, for the
/// variables in @p allowed. G is small (at most 5 + 3) and has a unit diagonal.
/// Small matrices of at most kMaxFitTerms rows and columns, on the stack.
constexpr int kMaxFitTerms = 12;
/// Every power term allowed (Q, N, B, K, R).
constexpr std::array<bool, kNoiseTerms> kAllTerms{{true, true, true, true, true}};
using SmallMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxFitTerms, kMaxFitTerms>;
using SmallVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxFitTerms, 1>;

inline Eigen::VectorXd nnls_gram(const Eigen::MatrixXd& G, const Eigen::VectorXd& h, const std::vector<bool>& allowed) {
    const Eigen::Index p = G.rows();
    Eigen::VectorXd x = Eigen::VectorXd::Zero(p);
    std::vector<bool> passive(static_cast<std::size_t>(p), false);
    const double tol = 1e-12 * std::max(h.cwiseAbs().maxCoeff(), 1e-300);
    auto solve_passive = [&](Eigen::VectorXd& z) {
        std::vector<Eigen::Index> idx;
        for (Eigen::Index j = 0; j < p; ++j)
            if (passive[static_cast<std::size_t>(j)]) idx.push_back(j);
        z.setZero(p);
        const auto q = static_cast<Eigen::Index>(idx.size());
        if (q == 0) return;
        SmallMatrix Gp(q, q);
        SmallVector hp(q);
        for (Eigen::Index a = 0; a < q; ++a) {
            hp[a] = h[idx[static_cast<std::size_t>(a)]];
            for (Eigen::Index b = 0; b < q; ++b) Gp(a, b) = G(idx[static_cast<std::size_t>(a)], idx[static_cast<std::size_t>(b)]);
            Gp(a, a) *= 1.0 + 1e-13;  // keeps a nearly collinear pair solvable
        }
        const SmallVector zp = Gp.llt().solve(hp);
        for (Eigen::Index a = 0; a < q; ++a) z[idx[static_cast<std::size_t>(a)]] = zp[a];
    };
    for (int outer = 0; outer < 3 * static_cast<int>(p) + 10; ++outer) {
        const Eigen::VectorXd w = h - G * x;
        Eigen::Index jmax = -1;
        double wmax = tol;
        for (Eigen::Index j = 0; j < p; ++j)
            if (allowed[static_cast<std::size_t>(j)] && !passive[static_cast<std::size_t>(j)] && w[j] > wmax) {
                wmax = w[j];
                jmax = j;
            }
        if (jmax < 0) break;
        passive[static_cast<std::size_t>(jmax)] = true;
        for (int inner = 0; inner < 3 * static_cast<int>(p) + 10; ++inner) {
            Eigen::VectorXd z;
            solve_passive(z);
            bool ok = z.allFinite();
            for (Eigen::Index j = 0; j < p && ok; ++j)
                if (passive[static_cast<std::size_t>(j)] && z[j] <= 0.0) ok = false;
            if (ok) {
                x = z;
                break;
            }
            if (!z.allFinite()) {
                passive[static_cast<std::size_t>(jmax)] = false;
                break;
            }
            double step = 1.0;
            for (Eigen::Index j = 0; j < p; ++j)
                if (passive[static_cast<std::size_t>(j)] && z[j] <= 0.0) step = std::min(step, x[j] / (x[j] - z[j]));
            x += step * (z - x);
            for (Eigen::Index j = 0; j < p; ++j)
                if (passive[static_cast<std::size_t>(j)] && x[j] <= 1e-14 * std::abs(z[j]) + 1e-300) {
                    passive[static_cast<std::size_t>(j)] = false;
                    x[j] = 0.0;
                }
        }
    }
    return x;
}

/// Paule-Mandel: the s2 >= 0 with sum e^2 / (v + s2) = dof (0 when sampling error explains e).
inline double model_error_variance(const Eigen::VectorXd& e, const Eigen::VectorXd& v, int dof) {
    if (dof <= 0) return 0.0;
    auto q = [&](double s2) { return (e.array().square() / (v.array() + s2)).sum() - dof; };
    if (q(0.0) <= 0.0) return 0.0;
    double lo = 0.0, hi = std::max(e.array().square().maxCoeff(), 1e-12);
    while (q(hi) > 0.0) hi *= 4.0;
    for (int it = 0; it < 40 && hi - lo > 1e-4 * hi; ++it) {
        const double mid = 0.5 * (lo + hi);
        (q(mid) > 0.0 ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
}

/// One reweighted fit of the points [k0, n) with the power terms in @p allowed and the given shapes.
struct Fit {
    std::vector<Shape> shapes;
    std::array<bool, kNoiseTerms> allowed = kAllTerms;
    Eigen::VectorXd c;   ///< weights: 5 power terms, then one per shape
    Eigen::VectorXd m;   ///< model at the points
    double sm2 = 0.0;    ///< model-error variance
    double bic = std::numeric_limits<double>::infinity();
    double deviance = std::numeric_limits<double>::infinity();  ///< -2 ln L (up to a constant)
    int k0 = 0;
    bool ok = false;

    /// Number of parameters: non-zero weights, the shapes of non-zero components, and s_m if used.
    int parameters() const {
        int p = 0;
        for (Eigen::Index j = 0; j < c.size(); ++j)
            if (c[j] > 0.0) p += is_power_column(j, shapes) ? 1 : 2;
        return p + (sm2 > 0.0 ? 1 : 0);
    }
    double model(double tau) const {
        double v = 0.0;
        for (Eigen::Index j = 0; j < c.size(); ++j)
            if (c[j] > 0.0) v += c[j] * design_basis(static_cast<int>(j), tau, shapes);
        return v;
    }
};

inline Fit irls(const FitPoints& d, int k0, const std::vector<Shape>& shapes, const std::array<bool, kNoiseTerms>& allowed,
                int iterations) {
    Fit f;
    f.shapes = shapes;
    f.allowed = allowed;
    f.k0 = k0;
    const int n = d.size() - k0;
    const int p = kNoiseTerms + static_cast<int>(shapes.size());
    Eigen::MatrixXd A(n, p);
    Eigen::VectorXd s2(n), v(n);
    for (int i = 0; i < n; ++i) {
        const double tau = d.tau[static_cast<std::size_t>(k0 + i)];
        for (int j = 0; j < p; ++j) A(i, j) = design_basis(j, tau, shapes);
        s2[i] = d.s2[static_cast<std::size_t>(k0 + i)];
        v[i] = d.v[static_cast<std::size_t>(k0 + i)];
    }
    std::vector<bool> free(static_cast<std::size_t>(p), true);
    for (int j = 0; j < kNoiseTerms; ++j) free[static_cast<std::size_t>(j)] = allowed[static_cast<std::size_t>(j)];
    Eigen::VectorXd m = s2, c = Eigen::VectorXd::Zero(p);
    double sm2 = 0.0;
    bool any = false;
    Eigen::MatrixXd Aw(n, p);
    Eigen::VectorXd bw(n), scale(p);
    // correlated points (generalized least squares): the sampling covariance R0 = rho o sqrt(v v'), its
    // eigenvectors for the model-error variance
    const bool gls = d.rho.rows() == d.size() && n > 1;
    Eigen::MatrixXd R0;
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig;
    if (gls) {
        const Eigen::VectorXd sv = v.cwiseSqrt();
        R0 = sv.asDiagonal() * d.rho.block(k0, k0, n, n) * sv.asDiagonal();
        eig.compute(R0);
    }
    auto total_cov = [&](double s) {
        Eigen::MatrixXd V = R0;
        V.diagonal().array() += s;
        return V;
    };
    for (int it = 0; it < iterations; ++it) {
        if (gls) {
            const Eigen::LLT<Eigen::MatrixXd> llt(total_cov(sm2));
            Aw = llt.matrixL().solve(m.cwiseInverse().asDiagonal() * A);
            bw = llt.matrixL().solve(s2.cwiseQuotient(m));
        } else {
            for (int i = 0; i < n; ++i) {
                const double w = 1.0 / (m[i] * std::sqrt(v[i] + sm2));
                Aw.row(i) = A.row(i) * w;
                bw[i] = s2[i] * w;
            }
        }
        for (int j = 0; j < p; ++j) {
            scale[j] = Aw.col(j).norm();
            if (!(scale[j] > 0.0) || !std::isfinite(scale[j])) {
                scale[j] = 1.0;
                free[static_cast<std::size_t>(j)] = false;
            }
            Aw.col(j) /= scale[j];
        }
        const Eigen::MatrixXd G = Aw.transpose() * Aw;
        const Eigen::VectorXd h = Aw.transpose() * bw;
        const Eigen::VectorXd cn = nnls_gram(G, h, free).cwiseQuotient(scale);
        const Eigen::VectorXd mn = A * cn;
        if (!(mn.minCoeff() > 0.0) || !mn.allFinite()) break;
        c = cn;
        m = mn;
        any = true;
        int np = 0;
        for (int j = 0; j < p; ++j)
            if (c[j] > 0.0) np += is_power_column(j, shapes) ? 1 : 2;
        const Eigen::VectorXd e = (s2.array() / m.array() - 1.0).matrix();
        sm2 = gls ? model_error_variance(eig.eigenvectors().transpose() * e, eig.eigenvalues().cwiseMax(0.0), n - np)
                  : model_error_variance(e, v, n - np);
    }
    f.c = c;
    f.m = m;
    f.sm2 = sm2;
    f.ok = any;
    if (any && gls) {
        // -2 ln L of the correlated residuals (design note: no dispersion; the correlation is modelled)
        const Eigen::LLT<Eigen::MatrixXd> llt(total_cov(sm2));
        const Eigen::VectorXd z = llt.matrixL().solve((s2.array() / m.array() - 1.0).matrix());
        double nll = z.squaredNorm();
        for (int i = 0; i < n; ++i) nll += 2.0 * std::log(m[i] * llt.matrixL()(i, i));
        f.deviance = nll;
        f.bic = nll + f.parameters() * std::log(static_cast<double>(n));
    } else if (any) {
        double nll = 0.0;
        for (int i = 0; i < n; ++i) {
            // the sampling part with the dispersion of correlated octave points (design note)
            const double V = kSamplingDispersion * v[i] + sm2, e = s2[i] / m[i] - 1.0;
            nll += std::log(m[i] * m[i] * V) + e * e / V;
        }
        f.deviance = nll;
        f.bic = nll + f.parameters() * std::log(static_cast<double>(n));
    }
    return f;
}

/// The range of shapes the fit may use on the fitted range [tau_lo, tau_hi] (tau0: sample period):
/// correlation times in [16 tau_lo, tau_hi / 2] (a bump seen over four octaves at least), frequencies in
/// [4 / tau_hi, 1 / (2 max(tau0, tau_lo))].
inline std::pair<double, double> shape_range(ComponentKind kind, double tau_lo, double tau_hi, double tau0) {
    if (kind == ComponentKind::gauss_markov) return {16.0 * tau_lo, tau_hi / 2.0};
    return {4.0 / tau_hi, std::min(0.5 / tau0, 0.5 / tau_lo)};
}

/// shape_range() on a grid: 2 per octave for T, 3 per octave for f.
inline std::vector<double> shape_grid(ComponentKind kind, double tau_lo, double tau_hi, double tau0) {
    std::vector<double> g;
    const auto [a, b] = shape_range(kind, tau_lo, tau_hi, tau0);
    const double per_octave = kind == ComponentKind::gauss_markov ? 2.0 : 3.0;
    if (!(b > a)) return g;
    const int k = static_cast<int>(std::ceil(std::log2(b / a) * per_octave));
    for (int i = 0; i <= k; ++i) g.push_back(a * std::pow(b / a, k == 0 ? 0.0 : static_cast<double>(i) / k));
    return g;
}

/// The largest share of the model's deviation that term @p q of @p f makes at a fitted point with at
/// least @p min_edf degrees of freedom: max_k 1 - sqrt(1 - c_q a_q(tau_k) / m_k).
inline double component_effect(const FitPoints& d, const Fit& f, int q, double min_edf = 0.0) {
    double best = 0.0;
    if (!(f.c[q] > 0.0)) return 0.0;
    for (int i = 0; i < d.size() - f.k0; ++i) {
        if (2.0 / d.v[static_cast<std::size_t>(f.k0 + i)] < min_edf) continue;
        const double share = f.c[q] * design_basis(q, d.tau[static_cast<std::size_t>(f.k0 + i)], f.shapes) / f.m[i];
        best = std::max(best, 1.0 - std::sqrt(std::max(1.0 - share, 0.0)));
    }
    return best;
}

/// Forward selection of shaped components on the points [k0, n) over the five power terms (design note).
inline Fit select_model(const FitPoints& d, int k0, double tau0, const NoiseFitOptions& opt, int iterations) {
    Fit best = irls(d, k0, {}, kAllTerms, iterations);
    if (!best.ok) return best;
    const double lo = d.tau[static_cast<std::size_t>(k0)], hi = d.tau.back();
    const int search_iterations = std::min(iterations, 3);
    for (;;) {
        int n_gm = 0, n_sin = 0;
        for (const auto& s : best.shapes)
            if (!s.filter) (s.kind == ComponentKind::gauss_markov ? n_gm : n_sin)++;
        Fit cand;
        for (ComponentKind kind : {ComponentKind::gauss_markov, ComponentKind::sinusoid}) {
            if (kind == ComponentKind::gauss_markov ? n_gm >= opt.max_gauss_markov : n_sin >= opt.max_sinusoids) continue;
            const auto grid = shape_grid(kind, lo, hi, tau0);
            Fit kbest;
            std::size_t ibest = 0;
            for (std::size_t i = 0; i < grid.size(); ++i) {
                auto shapes = best.shapes;
                shapes.push_back({kind, grid[i]});
                Fit f = irls(d, k0, shapes, kAllTerms, search_iterations);
                if (f.ok && f.bic < kbest.bic) {
                    kbest = std::move(f);
                    ibest = i;
                }
            }
            if (!kbest.ok) continue;
            // golden-section refinement of the shape in log space between the grid neighbours
            if (grid.size() > 2) {
                double a = std::log(grid[ibest == 0 ? 0 : ibest - 1]), b = std::log(grid[std::min(ibest + 1, grid.size() - 1)]);
                const double g = 0.5 * (std::sqrt(5.0) - 1.0);
                auto eval = [&](double lp) {
                    auto shapes = best.shapes;
                    shapes.push_back({kind, std::exp(lp)});
                    return irls(d, k0, shapes, kAllTerms, search_iterations);
                };
                double x1 = b - g * (b - a), x2 = a + g * (b - a);
                Fit f1 = eval(x1), f2 = eval(x2);
                for (int it = 0; it < 10; ++it) {
                    if (f1.bic < f2.bic) {
                        b = x2;
                        x2 = x1;
                        f2 = std::move(f1);
                        x1 = b - g * (b - a);
                        f1 = eval(x1);
                    } else {
                        a = x1;
                        x1 = x2;
                        f1 = std::move(f2);
                        x2 = a + g * (b - a);
                        f2 = eval(x2);
                    }
                }
                Fit& fr = f1.bic < f2.bic ? f1 : f2;
                if (fr.ok && fr.bic < kbest.bic) kbest = std::move(fr);
            }
            if (kbest.bic < cand.bic) cand = std::move(kbest);
        }
        if (!cand.ok) break;
        Fit full = irls(d, k0, cand.shapes, kAllTerms, iterations);
        if (full.ok) {
            const bool gm = full.shapes.back().kind == ComponentKind::gauss_markov;
            const double effect = component_effect(d, full, static_cast<int>(full.c.size()) - 1, gm ? kGaussMarkovMinEdf : 0.0);
            if (effect < (gm ? kGaussMarkovEffect : kComponentEffect)) break;
        }
        if (!(full.ok && full.bic < best.bic - opt.admit_bic && full.c[full.c.size() - 1] > 0.0)) break;
        best = std::move(full);
    }
    return best;
}

/// Jacobian of the model at @p tau with respect to the parameters of @p f (its non-zero weights, then
/// the log shapes of its non-zero components), in the order of @p params (fit_parameters(): 0..4 power,
/// 5 + i weight of shape i, -1 - i log shape of shape i).
inline Eigen::RowVectorXd model_gradient(const Fit& f, double tau, const std::vector<int>& params) {
    Eigen::RowVectorXd g(static_cast<Eigen::Index>(params.size()));
    for (std::size_t a = 0; a < params.size(); ++a) {
        const int q = params[a];
        if (q >= 0) {
            g[static_cast<Eigen::Index>(a)] = design_basis(q, tau, f.shapes);
        } else {
            const std::size_t i = static_cast<std::size_t>(-1 - q);
            Shape up = f.shapes[i], dn = f.shapes[i];
            const double h = 1e-4;
            up.p *= std::exp(h);
            dn.p *= std::exp(-h);
            g[static_cast<Eigen::Index>(a)] =
                f.c[kNoiseTerms + static_cast<Eigen::Index>(i)] * (shaped_basis(up, tau) - shaped_basis(dn, tau)) / (2.0 * h);
        }
    }
    return g;
}

inline std::vector<int> fit_parameters(const Fit& f) {
    std::vector<int> params;
    for (int j = 0; j < static_cast<int>(f.c.size()); ++j)
        if (f.c[j] > 0.0) params.push_back(j);
    for (std::size_t i = 0; i < f.shapes.size(); ++i)
        if (f.c[kNoiseTerms + static_cast<Eigen::Index>(i)] > 0.0 && !f.shapes[i].filter) params.push_back(-1 - static_cast<int>(i));
    return params;
}

/// Inflated covariance of the parameters of @p f (design note); empty when not determined.
inline Eigen::MatrixXd fit_covariance(const FitPoints& d, const Fit& f, const std::vector<int>& params,
                                      int leave_out = -1, bool inflated = true) {
    const int n = d.size() - f.k0;
    const auto q = static_cast<Eigen::Index>(params.size());
    Eigen::MatrixXd F = Eigen::MatrixXd::Zero(q, q);
    for (int i = 0; i < n; ++i) {
        if (i == leave_out) continue;
        const double tau = d.tau[static_cast<std::size_t>(f.k0 + i)];
        const double V = d.v[static_cast<std::size_t>(f.k0 + i)] + f.sm2;
        const Eigen::RowVectorXd g = model_gradient(f, tau, params) / f.m[i];
        F.noalias() += g.transpose() * g / V;
    }
    if (q == 0) return F;
    Eigen::VectorXd s = F.diagonal().cwiseSqrt();
    for (Eigen::Index a = 0; a < q; ++a)
        if (!(s[a] > 0.0)) return Eigen::MatrixXd();
    const Eigen::MatrixXd Fs = s.cwiseInverse().asDiagonal() * F * s.cwiseInverse().asDiagonal();
    Eigen::LLT<Eigen::MatrixXd> llt(Fs);
    if (llt.info() != Eigen::Success) return Eigen::MatrixXd();
    Eigen::MatrixXd cov = llt.solve(Eigen::MatrixXd::Identity(q, q));
    cov = s.cwiseInverse().asDiagonal() * cov * s.cwiseInverse().asDiagonal();
    if (!cov.allFinite() || (cov.diagonal().array() < 0.0).any()) return Eigen::MatrixXd();
    if (!inflated) return cov;
    for (Eigen::Index a = 0; a < q; ++a)
        for (Eigen::Index b = 0; b < q; ++b) {
            const auto fac = [&](int p) { return p >= 0 && p < 2 ? kCorrelationInflation : kLongTauInflation; };
            cov(a, b) *= std::sqrt(fac(params[static_cast<std::size_t>(a)]) * fac(params[static_cast<std::size_t>(b)]));
        }
    return cov;
}

/// The statistics of total.hpp whose expectation fit_noise() relates to the Allan variance.
inline bool fits_total(Statistic s) {
    return s == Statistic::theoh || s == Statistic::theobr || s == Statistic::totdev || s == Statistic::theo1;
}

inline void check_fit_input(const AllanResult& r, const ConfidenceResult& ci) {
    ALLANINS_CHECK(r.statistic == Statistic::oadev || r.statistic == Statistic::adev || fits_total(r.statistic),
                   "the noise model is that of the Allan variance: give an oadev, adev, theoh, theobr, totdev or "
                   "theo1 result, got ", name(r.statistic));
    ALLANINS_CHECK(ci.edf.rows() == r.dev.rows() && ci.edf.cols() == r.dev.cols(), "the confidence result is ",
                   ci.edf.rows(), " x ", ci.edf.cols(), ", the deviation ", r.dev.rows(), " x ", r.dev.cols());
    ALLANINS_CHECK(r.dev.rows() >= 1 && r.dev.cols() >= 1, "the result has no point");
    ALLANINS_CHECK(static_cast<Eigen::Index>(r.m.size()) == r.dev.rows() && r.taus.size() == r.dev.rows(),
                   "the result has ", r.m.size(), " averaging factors and ", r.taus.size(), " taus for ", r.dev.rows(),
                   " rows");
}

/// 5 % chi-squared quantile: exact for few degrees of freedom, Wilson-Hilferty (relative error below
/// 1e-3 there) beyond 50, where the exact series would cost milliseconds per channel.
inline double chi2_q05(double nu) {
    const double h = 2.0 / (9.0 * nu);
    return nu > 50.0 ? nu * std::pow(1.0 - h - kUpperBoundZ * std::sqrt(h), 3) : chi2_quantile(0.05, nu);
}

/// The curve's own 95 % bound on the squared coefficient of power term @p j: no term lies above the
/// curve, so c_j <= min_k U_k / a_j(tau_k) over the fitted points with at least @p min_edf degrees of
/// freedom, U_k the 95 % chi-squared upper limit of the variance at point k.
inline double curve_bound(const FitPoints& d, int k0, int j, double min_edf = 0.0) {
    double bound = std::numeric_limits<double>::infinity();
    for (int i = k0; i < d.size(); ++i) {
        const double nu = 2.0 / d.v[static_cast<std::size_t>(i)];
        if (nu < min_edf) continue;
        bound = std::min(bound, d.s2[static_cast<std::size_t>(i)] * nu / chi2_q05(nu) / noise_basis(j, d.tau[static_cast<std::size_t>(i)]));
    }
    return bound;
}

/// The fit of @p fit's points and terms less the terms @p qs (indices into Fit::c: power terms 0..4,
/// then kNoiseTerms + i for shape i).
inline Fit fit_without(const FitPoints& d, const Fit& fit, const std::vector<int>& qs, int iterations) {
    std::array<bool, kNoiseTerms> allowed = fit.allowed;
    std::vector<Shape> shapes;
    for (std::size_t i = 0; i < fit.shapes.size(); ++i)
        if (std::find(qs.begin(), qs.end(), kNoiseTerms + static_cast<int>(i)) == qs.end()) shapes.push_back(fit.shapes[i]);
    for (int q : qs)
        if (q < kNoiseTerms) allowed[static_cast<std::size_t>(q)] = false;
    return irls(d, fit.k0, shapes, allowed, iterations);
}

/// Whether the likelihood pins the terms @p qs of @p fit: the deviance, scaled by the variance inflation
/// of the terms (the overlapping octave points are correlated: a quasi-likelihood's dispersion), rises
/// by more than kResolveDeviance without them, also with any one of the last kResolveLeaveOut points
/// left out.
inline bool likelihood_pins(const FitPoints& d, const Fit& fit, const std::vector<int>& qs, int iterations) {
    if (qs.empty()) return false;
    double dispersion = kCorrelationInflation;
    for (int q : qs)
        if (q >= 2) dispersion = kLongTauInflation;
    const double threshold = kResolveDeviance * dispersion;
    const Fit f = fit_without(d, fit, qs, iterations);
    if (f.ok && !(f.deviance - fit.deviance > threshold)) return false;
    const int n = d.size();
    for (int k = std::max(fit.k0, n - kResolveLeaveOut); k < n && n - fit.k0 > kResolveLeaveOut + 2; ++k) {
        FitPoints e = d;
        e.tau.erase(e.tau.begin() + k);
        e.s2.erase(e.s2.begin() + k);
        e.v.erase(e.v.begin() + k);
        const Fit with = irls(e, fit.k0, fit.shapes, fit.allowed, iterations);
        const Fit without = fit_without(e, with, qs, iterations);
        if (with.ok && without.ok && !(without.deviance - with.deviance > threshold)) return false;
    }
    return true;
}

/// The lowest value of @p f's model over [lo, hi] and its tau: a grid of 40 points per decade, then a
/// ternary search between the grid neighbours of the lowest.
inline std::pair<double, double> model_floor(const Fit& f, double lo, double hi) {
    double tmin = lo, vmin = f.model(lo);
    const int grid = std::max(2, static_cast<int>(std::ceil(std::log10(hi / lo) * 40.0)));
    for (int i = 1; i <= grid; ++i) {
        const double t = lo * std::pow(hi / lo, static_cast<double>(i) / grid);
        const double v = f.model(t);
        if (v < vmin) {
            vmin = v;
            tmin = t;
        }
    }
    double a = std::max(lo, tmin / std::pow(hi / lo, 1.0 / grid)), b = std::min(hi, tmin * std::pow(hi / lo, 1.0 / grid));
    for (int it = 0; it < 40; ++it) {
        const double x1 = a * std::pow(b / a, 1.0 / 3.0), x2 = a * std::pow(b / a, 2.0 / 3.0);
        if (f.model(x1) < f.model(x2))
            b = x2;
        else
            a = x1;
    }
    const double t = std::sqrt(a * b), v = f.model(t);
    if (v < vmin) return {v, t};
    return {vmin, tmin};
}

/// The best fit of @p fit's points with the flicker term replaced by one more Gauss-Markov process (its
/// correlation time on shape_grid(), then refined) and K and R free: the alternative that makes a floor
/// without flicker.
inline Fit flicker_alternative(const FitPoints& d, const Fit& fit, double tau0, int iterations) {
    std::array<bool, kNoiseTerms> allowed = fit.allowed;
    allowed[2] = false;
    allowed[3] = allowed[4] = true;
    const auto grid = shape_grid(ComponentKind::gauss_markov, d.tau[static_cast<std::size_t>(fit.k0)], d.tau.back(), tau0);
    Fit best;
    double tbest = 0.0;
    auto eval = [&](double T) {
        auto shapes = fit.shapes;
        shapes.push_back({ComponentKind::gauss_markov, T});
        return irls(d, fit.k0, shapes, allowed, iterations);
    };
    for (double T : grid) {
        Fit f = eval(T);
        if (f.ok && f.deviance < best.deviance) {
            best = std::move(f);
            tbest = T;
        }
    }
    if (!best.ok || grid.size() < 2) return best;
    const double step = std::log(grid[1] / grid[0]);
    double a = std::log(tbest) - step, b = std::log(tbest) + step;
    for (int it = 0; it < 12; ++it) {
        const double x1 = a + (b - a) / 3.0, x2 = b - (b - a) / 3.0;
        Fit f1 = eval(std::exp(x1)), f2 = eval(std::exp(x2));
        if (f1.ok && f1.deviance < best.deviance) best = f1;
        if (f2.ok && f2.deviance < best.deviance) best = f2;
        if (!(f1.ok && f2.ok)) break;
        if (f1.deviance < f2.deviance)
            b = x2;
        else
            a = x1;
    }
    return best;
}

/// The relative 1-sigma of @p f's model at @p tau (delta method with the covariance @p cov of the
/// parameters @p params), as of a deviation: sd(model) / (2 model); 1 where the covariance is empty.
inline double model_rel_sd(const Fit& f, const Eigen::MatrixXd& cov, const std::vector<int>& params, double tau) {
    if (cov.size() == 0) return 1.0;
    const Eigen::RowVectorXd g = model_gradient(f, tau, params);
    return std::sqrt(std::max((g * cov * g.transpose())(0, 0), 0.0)) / (2.0 * f.model(tau));
}

/// Fits one channel; writes row @p c of @p out.
inline void fit_channel(const FitPoints& d, double tau0, double duration, const NoiseFitOptions& opt, Eigen::Index c,
                        NoiseCoefficients& out) {
    const int n = d.size();
    // 1. the sensor-filter region: from the shortest tau, a point is left out while it lies below the model
    //    fitted to the points after it by more than 6 % and 3 sampling standard deviations
    int k0 = 0;
    if (opt.detect_filter) {
        std::vector<Shape> shapes;  // the components found once, on the points after the first
        bool selected = false;
        while (k0 + 1 < n / 3) {
            // those components, less those that the shorter range no longer admits
            std::vector<Shape> valid;
            for (const auto& sh : shapes) {
                const auto [a, b] = shape_range(sh.kind, d.tau[static_cast<std::size_t>(k0 + 1)], d.tau.back(), tau0);
                if (sh.p >= a * (1.0 - 1e-9) && sh.p <= b * (1.0 + 1e-9)) valid.push_back(sh);
            }
            const Fit rest = selected ? irls(d, k0 + 1, valid, kAllTerms, opt.iterations)
                                      : select_model(d, k0 + 1, tau0, opt, opt.iterations);
            if (!rest.ok) break;
            if (!selected) shapes = rest.shapes;
            selected = true;
            const double pred = rest.model(d.tau[static_cast<std::size_t>(k0)]);
            const double e0 = d.s2[static_cast<std::size_t>(k0)] / pred - 1.0;
            const double sd = std::sqrt(d.v[static_cast<std::size_t>(k0)]);
            if (!(pred > 0.0) || !(e0 < -std::max(3.0 * sd, 0.06))) break;
            ++k0;
        }
    }
    // 2. the components, chosen on the power-law model (by the likelihood of the correlated points where
    //    asked, design note), and dropped again when the final set no longer needs one of them
    //    (the correlation is that of the power-law fit's model; copied points carry it, only when asked)
    FitPoints dc;
    if (opt.correlated_selection && !d.m.empty() && n <= kCorrelationMaxPoints) {
        const Fit base = irls(d, k0, {}, kAllTerms, opt.iterations);
        ALLANINS_CHECK(base.ok, "channel ", c, ": the noise model could not be fitted to the curve");
        dc = d;
        dc.rho = avar_correlation(d.m, duration / tau0 + 1.0, base.c.data(), tau0);
    }
    const FitPoints& ds = dc.rho.size() ? dc : d;
    Fit sel = select_model(ds, k0, tau0, opt, opt.iterations);
    ALLANINS_CHECK(sel.ok, "channel ", c, ": the noise model could not be fitted to the curve");
    for (bool dropped = dc.rho.size() > 0; dropped && !sel.shapes.empty();) {
        dropped = false;
        for (std::size_t i = 0; i < sel.shapes.size() && !dropped; ++i) {
            Fit f = fit_without(ds, sel, {kNoiseTerms + static_cast<int>(i)}, opt.iterations);
            if (f.ok && f.bic - sel.bic < opt.admit_bic) {
                sel = std::move(f);
                dropped = true;
            }
        }
    }
    // past a detected filter region the white noise's Allan variance still carries the filter's
    // correction -N^2 kappa / tau^2 (design note): its own column, in place of Q, in the final fit
    std::array<bool, kNoiseTerms> terms = kAllTerms;
    std::vector<Shape> shapes = sel.shapes;
    if (k0 > 0 && opt.filter_correction) {
        terms[0] = false;
        shapes.push_back({ComponentKind::gauss_markov, 0.0, true});
    }
    Fit fit = dc.rho.size() || shapes.size() != sel.shapes.size() ? irls(d, k0, shapes, terms, opt.iterations) : std::move(sel);
    if (k0 > 0 && opt.filter_correction) {
        // Q and the filter's correction are one signed 1/tau^2 term: where quantization outweighs the
        // correction (a curve that falls as 1/tau over decades past a bent first point) the term is
        // positive, and the column in Q's place, whose weight cannot be negative, could not follow it
        Fit with_q = irls(d, k0, sel.shapes, kAllTerms, opt.iterations);
        if (with_q.ok && (!fit.ok || with_q.bic < fit.bic)) fit = std::move(with_q);
    }
    ALLANINS_CHECK(fit.ok, "channel ", c, ": the noise model could not be fitted to the curve");
    const int nf = n - k0;
    // 3. backward elimination: a power-law term goes when the fit without it has a Bayesian information
    //    criterion less than kKeepTermBic above the fit with it (it does not earn its place), a component
    //    when it is less than the admission threshold above (the filter's correction as a power term)
    for (;;) {
        Fit best_without;
        double best_margin = 0.0;
        for (int q = 0; q < static_cast<int>(fit.c.size()); ++q) {
            if (!(fit.c[q] > 0.0)) continue;
            const bool power = is_power_column(q, fit.shapes);
            Fit f = fit_without(d, fit, {q}, opt.iterations);
            const double margin = f.bic - fit.bic - (power ? kKeepTermBic : opt.admit_bic);
            if (f.ok && margin < best_margin) {
                best_margin = margin;
                best_without = std::move(f);
            }
        }
        if (!best_without.ok) break;
        fit = std::move(best_without);
    }
    // zero-weight terms are out of the model
    for (int j = 0; j < kNoiseTerms; ++j)
        if (!(fit.c[j] > 0.0)) fit.allowed[static_cast<std::size_t>(j)] = false;
    // 4. coefficients
    const auto params = fit_parameters(fit);
    const Eigen::MatrixXd cov = fit_covariance(d, fit, params);
    auto sd_of = [&](int q) {
        for (std::size_t a = 0; a < params.size(); ++a)
            if (params[a] == q && cov.size()) return std::sqrt(cov(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(a)));
        return std::numeric_limits<double>::infinity();
    };
    NoiseModel model;
    for (int j = 0; j < kNoiseTerms; ++j) model.power[j] = std::max(fit.c[j], 0.0);
    for (std::size_t i = 0; i < fit.shapes.size(); ++i) {
        const double w = fit.c[kNoiseTerms + static_cast<Eigen::Index>(i)];
        if (!(w > 0.0) || fit.shapes[i].filter) continue;
        NoiseComponent comp;
        comp.kind = fit.shapes[i].kind;
        comp.weight = w;
        comp.shape = fit.shapes[i].p;
        comp.weight_sd = sd_of(kNoiseTerms + static_cast<int>(i));
        comp.shape_sd = fit.shapes[i].p * sd_of(-1 - static_cast<int>(i));
        model.components.push_back(comp);
    }
    // bounds of unresolved power-law terms: the unconstrained fit of every term at the final weights, and
    // the curve itself (a term alone cannot exceed the 95 % upper limit of sigma^2 at any point)
    Fit every = fit;
    std::vector<int> all_params;
    for (int j = 0; j < kNoiseTerms; ++j) {
        every.c[j] = std::max(every.c[j], 1e-300);  // present in the model, at (almost) zero
        all_params.push_back(j);
    }
    for (int q : params)  // (Q and the filter's column are one signed 1/tau^2 term here)
        if (q < 0 || !is_power_column(q, fit.shapes)) all_params.push_back(q);
    const Eigen::MatrixXd raw_all = nf > static_cast<int>(all_params.size()) ? fit_covariance(d, every, all_params, -1, false)
                                                                             : Eigen::MatrixXd();
    Eigen::VectorXd c_all, sd_all;
    if (raw_all.size()) {
        // the unconstrained optimum, one Gauss-Newton step from the constrained one
        Eigen::VectorXd score = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(all_params.size()));
        for (int i = 0; i < nf; ++i) {
            const double tau = d.tau[static_cast<std::size_t>(k0 + i)];
            const double V = d.v[static_cast<std::size_t>(k0 + i)] + fit.sm2;
            const Eigen::RowVectorXd g = model_gradient(every, tau, all_params) / fit.m[i];
            score += g.transpose() * ((d.s2[static_cast<std::size_t>(k0 + i)] / fit.m[i] - 1.0) / V);
        }
        const Eigen::VectorXd step = raw_all * score;
        c_all.resize(kNoiseTerms);
        sd_all.resize(kNoiseTerms);
        for (int j = 0; j < kNoiseTerms; ++j) {
            c_all[j] = std::max(fit.c[j], 0.0) + step[j];
            sd_all[j] = std::sqrt(raw_all(j, j) * (j < 2 ? kCorrelationInflation : kLongTauInflation));
        }
    }
    // a term is resolved when it is above 2 standard deviations, also with any one point left out (the
    // last points of a curve have 1 to 4 degrees of freedom and a skewed distribution)
    auto significant = [&](int j) {
        const double sd = sd_of(j);
        if (!(fit.c[j] > 0.0) || !std::isfinite(sd) || !(fit.c[j] > 2.0 * sd)) return false;
        Eigen::Index ai = -1;
        for (std::size_t a = 0; a < params.size(); ++a)
            if (params[a] == j) ai = static_cast<Eigen::Index>(a);
        for (int k = 0; k < nf && nf > 2; ++k) {
            const Eigen::MatrixXd raw = fit_covariance(d, fit, params, k, false);
            if (raw.size() == 0) return false;
            // the estimate without point k, one Gauss-Newton step from the full fit
            const double tau = d.tau[static_cast<std::size_t>(k0 + k)];
            const double V = d.v[static_cast<std::size_t>(k0 + k)] + fit.sm2;
            const Eigen::RowVectorXd g = model_gradient(fit, tau, params) / fit.m[k];
            const double ek = d.s2[static_cast<std::size_t>(k0 + k)] / fit.m[k] - 1.0;
            const Eigen::VectorXd shift = -raw * g.transpose() * (ek / V);
            const double fac = j < 2 ? kCorrelationInflation : kLongTauInflation;
            if (!(fit.c[j] + shift[ai] > 2.0 * std::sqrt(raw(ai, ai) * fac))) return false;
        }
        return true;
    };
    for (int j = 0; j < kNoiseTerms; ++j) {
        if (j == 2) continue;
        const double sd = sd_of(j);
        const bool res = significant(j) && likelihood_pins(d, fit, {j}, opt.iterations);
        out.resolved(c, j) = res;
        out.squared(c, j) = fit.c[j] > 0.0 ? fit.c[j] : 0.0;
        out.squared_sd(c, j) = std::isfinite(sd) ? sd : 0.0;
        if (res) {
            out.value(c, j) = std::sqrt(fit.c[j]);
            out.sigma(c, j) = sd / (2.0 * out.value(c, j));
            continue;
        }
        double bound2 = curve_bound(d, k0, j);
        double sd_full = std::numeric_limits<double>::quiet_NaN();
        if (c_all.size() && c_all.allFinite() && sd_all.allFinite()) {
            sd_full = sd_all[j];
            const double fb = std::max(c_all[j], 0.0) + kUpperBoundZ * sd_full;
            if (std::isfinite(fb) && fb > 0.0) bound2 = std::min(bound2, fb);
        }
        out.value(c, j) = std::sqrt(bound2);
        out.squared_sd(c, j) = std::isfinite(sd_full) && sd_full > 0.0 ? sd_full : bound2;
        out.sigma(c, j) = std::sqrt(out.squared_sd(c, j));
    }
    out.squared(c, 2) = std::max(fit.c[2], 0.0);
    out.squared_sd(c, 2) = std::isfinite(sd_of(2)) ? sd_of(2) : 0.0;
    // 5. B from the floor of the model over the range the record supports: the fitted points with at
    //    least kFloorMinEdf degrees of freedom (the last few rest on a handful of differences)
    const double lo = d.tau[static_cast<std::size_t>(k0)];
    double hi = lo;
    for (int i = 0; i < nf; ++i)
        if (2.0 / d.v[static_cast<std::size_t>(k0 + i)] >= kFloorMinEdf) hi = d.tau[static_cast<std::size_t>(k0 + i)];
    if (!(hi > lo)) hi = d.tau.back();
    double vmin = 0.0, tmin = lo;
    std::tie(vmin, tmin) = model_floor(fit, lo, hi);
    const double ff = flicker_floor_factor();
    // local log-log slope of the model deviation at the floor (0 at an interior minimum)
    const double t_up = std::min(hi, tmin * 1.01), t_dn = std::max(lo, tmin / 1.01);
    const double slope = 0.5 * std::log(fit.model(t_up) / fit.model(t_dn)) / std::log(t_up / t_dn);
    out.value(c, 2) = std::sqrt(vmin) / ff;
    // no claimed 1-sigma below the Cramer-Rao bound of a record of this length for the fitted N, B and K
    // (a rate random walk takes its share of the long-tau bins: with K the bound is larger)
    const double k_fit = fit.c[3] > 0.0 ? std::sqrt(fit.c[3]) : 0.0;
    const bool bounded = fit.c[1] > 0.0 && std::floor(duration / tau0 / 2.0) >= 2.0;
    auto bound = [&](double b) { return bias_instability_precision(std::sqrt(fit.c[1]), b, 1.0 / tau0, duration, k_fit); };
    double rel_sd = model_rel_sd(fit, cov, params, tmin);
    if (bounded) rel_sd = std::max(rel_sd, bound(out.value(c, 2)));
    out.sigma(c, 2) = out.value(c, 2) * std::min(rel_sd, 1.0);
    // the terms that make a bias instability: the flicker and the components (a Gauss-Markov process can
    // stand in for part of the flicker, so the test is of the floor, not of one term); not K or R: the
    // minimum of white noise and a rate random walk is no bias instability. The floor must be flat: the
    // terms' shares at the floor weighted by the squares of their own log-log slopes there,
    // sum_j share_j s_j^2 (the curvature of ln sigma^2 over ln tau at a minimum of power-law terms), at
    // most 1 - kBiasFloorShare: 1 for the V of white noise and K, whatever term makes the rising side
    // (a Gauss-Markov process far below its correlation time rises as K does), 0 for flicker or a
    // Gauss-Markov process at its peak
    std::vector<int> bias_terms;
    for (int q = 2; q < static_cast<int>(fit.c.size()); ++q)
        if (fit.c[q] > 0.0 && (q == 2 || !is_power_column(q, fit.shapes))) bias_terms.push_back(q);
    double steepness = 0.0;
    {
        const double h = 0.35;  // half an octave on either side
        for (int q = 0; q < static_cast<int>(fit.c.size()); ++q) {
            if (!(fit.c[q] > 0.0)) continue;
            auto term = [&](double t) { return fit.c[q] * design_basis(q, t, fit.shapes); };
            const double up = term(tmin * std::exp(h)), dn = term(tmin * std::exp(-h));
            const double slope_q = up / dn > 0.0 && std::isfinite(up / dn) ? std::log(up / dn) / (2.0 * h) : 0.0;
            steepness += term(tmin) / vmin * slope_q * slope_q;
        }
    }
    // the likelihood must want them with K and R re-fitted (a profile likelihood at B = 0): K may have been
    // eliminated because a component stood in for it
    Fit profiled;
    if (!fit.allowed[3] || !fit.allowed[4]) {
        std::array<bool, kNoiseTerms> with_kr = fit.allowed;
        with_kr[3] = with_kr[4] = true;
        profiled = irls(d, fit.k0, fit.shapes, with_kr, opt.iterations);
    }
    const Fit& for_bias = profiled.ok ? profiled : fit;
    // the interval of B closes below: some B_lo = B e^-x lies 2 standard deviations below B with the
    // standard deviation the record allows at B_lo itself (the bound grows as B falls: fewer bins hold
    // the flicker), x >= 2 max(rel_sd, bound(N, B_lo, K)); a score interval, with the Fisher information
    // taken at the end of the interval rather than at the estimate
    bool closes = false;
    const double flicker_share = std::max(fit.c[2], 0.0) * noise_basis(2, tmin) / vmin;
    if (flicker_share >= kFlickerFloorShare && bounded) {
        for (double x = 0.05; x <= kBiasLowestLog && !closes; x += 0.05)
            closes = x >= kResolveZ * std::max(rel_sd, bound(out.value(c, 2) * std::exp(-x)));
    } else {
        closes = true;  // a floor that flicker does not make (a Gauss-Markov process): the Wald interval
                        // and the likelihood ratio alone
    }
    // resolved: flat at the floor, made by the bias terms, its square above 2 sigma, and the likelihood
    // rejects the model without them; otherwise the floor is not reached (or is the crossing of white
    // noise and K) and the model's lowest value is an upper bound on it (in expectation, as
    // read_slopes' bounds are); value + 1.645 sigma bounds it at 95 %
    out.resolved(c, 2) = std::abs(slope) <= kFloorSlopeTolerance && steepness <= 1.0 - kBiasFloorShare && rel_sd < kBiasResolvedRelSd &&
                         closes && likelihood_pins(d, for_bias, bias_terms, opt.iterations);
    // (f) the floor is pinned whatever makes it: where the likelihood does not reject a Gauss-Markov
    //     process in flicker's place (K and R free), B stays resolved only if the floor is determined under
    //     both, sqrt(max(sd, sd_alt)^2 + ln(B_alt / B)^2) < kBiasResolvedRelSd; B's 1-sigma is then its
    //     spread over the two models weighted by their BIC (a model average about B), never below its own
    //     (design note; issue 19's Gauss-Markov records)
    if (out.resolved(c, 2) && fit.c[2] > 0.0) {
        const Fit alt = flicker_alternative(d, for_bias, tau0, opt.iterations);
        if (alt.ok && alt.deviance - for_bias.deviance <= kResolveDeviance * kLongTauInflation) {
            double v_alt = 0.0, t_alt = lo;
            std::tie(v_alt, t_alt) = model_floor(alt, lo, hi);
            const double spread = std::abs(std::log(std::sqrt(v_alt) / ff / out.value(c, 2)));
            const auto alt_params = fit_parameters(alt);
            const double alt_sd = model_rel_sd(alt, fit_covariance(d, alt, alt_params), alt_params, t_alt);
            const double worst = std::max(rel_sd, alt_sd);
            const double robust = std::sqrt(worst * worst + spread * spread);
            const double w = 1.0 / (1.0 + std::exp(0.5 * (alt.bic - for_bias.bic)));
            const double averaged = std::sqrt((1.0 - w) * rel_sd * rel_sd + w * (alt_sd * alt_sd + spread * spread));
            out.resolved(c, 2) = robust < kBiasResolvedRelSd;
            rel_sd = std::max(rel_sd, averaged);
            out.sigma(c, 2) = out.value(c, 2) * std::min(rel_sd, 1.0);
        }
    }
    if (!out.resolved(c, 2)) {
        // unresolved: value + 1.645 sigma must also hold the curve's own bound on the flicker (its points
        // with at least kFloorMinEdf degrees of freedom, over which the floor is read): where the model's
        // floor is low (a Gauss-Markov process or K took part of it) the model alone bounded the floor in
        // 0.60-0.90 of the misspecified records (design note)
        const double b_curve = std::sqrt(curve_bound(d, k0, 2, kFloorMinEdf));
        if (std::isfinite(b_curve) && b_curve > out.value(c, 2) + kUpperBoundZ * out.sigma(c, 2))
            out.sigma(c, 2) = (b_curve - out.value(c, 2)) / kUpperBoundZ;
    }
    // 6. goodness of fit
    FitQuality q;
    q.tau_lo = lo;
    q.tau_hi = d.tau.back();
    q.points = nf;
    q.excluded_short = k0;
    q.model_error = 0.5 * std::sqrt(fit.sm2);
    q.floor_tau = tmin;
    double chi2 = 0.0;
    q.adequate = true;
    int run = 0;
    double run_fisher = 0.0;
    for (int i = 0; i < nf; ++i) {
        const double s2 = d.s2[static_cast<std::size_t>(k0 + i)], v = d.v[static_cast<std::size_t>(k0 + i)];
        const double e = s2 / fit.m[i] - 1.0;
        chi2 += e * e / v;
        const double rel = std::abs(std::sqrt(fit.m[i] / s2) - 1.0);
        const double zs = std::abs(std::log(fit.m[i] / s2)) / std::sqrt(v);
        if (rel > q.worst_rel) {
            q.worst_rel = rel;
            q.worst_tau = d.tau[static_cast<std::size_t>(k0 + i)];
        }
        q.worst_sigma = std::max(q.worst_sigma, zs);
        if (rel > 0.15 && zs > 3.0) q.adequate = false;
        // a run of points that the model overshoots by 15 % or more (a rate random walk or ramp that the
        // curve does not take), judged together by Fisher's combination of each point's exact chi-squared
        // probability of lying this low (design note)
        if (std::sqrt(fit.m[i] / s2) - 1.0 >= kRunExcess) {
            const double nu = 2.0 / v;
            run_fisher -= 2.0 * std::log(std::max(detail::chi2_cdf(nu * s2 / fit.m[i], nu), 1e-300));
            if (++run >= kRunPoints && run_fisher > detail::chi2_quantile(1.0 - kRunLevel, 2.0 * run)) q.adequate = false;
        } else {
            run = 0;
            run_fisher = 0.0;
        }
    }
    q.chi2_dof = chi2 / std::max(1, nf - fit.parameters() + (fit.sm2 > 0.0 ? 1 : 0));
    out.quality[static_cast<std::size_t>(c)] = q;
    out.models[static_cast<std::size_t>(c)] = model;
}

/// A result for C channels: every coefficient zero and unresolved, one (empty) model per channel.
inline NoiseCoefficients sized_coefficients(Eigen::Index C) {
    NoiseCoefficients out;
    out.value.setZero(C, kNoiseTerms);
    out.sigma.setZero(C, kNoiseTerms);
    out.resolved.setConstant(C, kNoiseTerms, false);
    out.squared.setZero(C, kNoiseTerms);
    out.squared_sd.setZero(C, kNoiseTerms);
    out.models.resize(static_cast<std::size_t>(C));
    return out;
}

}  // namespace detail

ALLANINS_INLINE NoiseCoefficients fit_noise(const AllanResult& r, const ConfidenceResult& ci, const NoiseFitOptions& opt) {
    detail::check_fit_input(r, ci);
    ALLANINS_CHECK(opt.iterations >= 1, "iterations must be >= 1, got ", opt.iterations);
    ALLANINS_CHECK(opt.max_gauss_markov >= 0 && opt.max_sinusoids >= 0, "the numbers of components must be >= 0");
    ALLANINS_CHECK(std::isfinite(opt.admit_bic) && opt.admit_bic >= 0.0, "admit_bic must be finite and >= 0, got ",
                   opt.admit_bic);
    const Eigen::Index M = r.dev.rows(), C = r.dev.cols();
    NoiseCoefficients out = detail::sized_coefficients(C);
    out.fitted = true;
    out.quality.resize(static_cast<std::size_t>(C));
    std::vector<detail::FitPoints> pts(static_cast<std::size_t>(C));
    const bool has_alpha = ci.alpha.rows() == M && ci.alpha.cols() == C;
    const bool total = detail::fits_total(r.statistic);
    // a plain totdev or theo1 value times its bias factor is the one whose expectation is the Allan variance
    const bool debias = (r.statistic == Statistic::totdev || r.statistic == Statistic::theo1) && !opt.bias_corrected;
    ALLANINS_CHECK(!debias || has_alpha, "a plain ", name(r.statistic),
                   " result needs the noise type of each point (alpha) to relate it to the Allan variance");
    // the noise type may only get redder with tau (see the design note): a point identified as whiter
    // than a shorter one gets the EDF of the redder type, by its own statistic's formula (a Theo point of
    // a theoh result, tau = 0.75 m tau0, Theo1's; its Allan points the overlapping Allan deviation's). A
    // total or Theo point takes the smaller of that and its own: TheoH's points may come from the record
    // at a lower rate (with_theoh), whose m and length the result no longer carries, and Theo1's EDF at
    // the result's m and length is only near theirs
    auto edf_as = [&](int alpha, Eigen::Index k, double own) {
        const std::int64_t m = r.m[static_cast<std::size_t>(k)];
        if (!total) return edf(r.statistic, alpha, m, r.n_phase);
        const bool allan_point = is_theo_family(r.statistic) &&
                                 std::abs(r.taus[k] - 0.75 * static_cast<double>(m) * r.tau0) > 1e-9 * r.taus[k];
        return std::min(own, allan_point ? edf(Statistic::oadev, alpha, m, r.n_phase) : detail::total_edf(r.statistic, alpha, m, r.n_phase));
    };
    for (Eigen::Index c = 0; c < C; ++c) {
        auto& d = pts[static_cast<std::size_t>(c)];
        int a_prev = 2;
        for (Eigen::Index k = 0; k < M; ++k) {
            const double tau = r.taus[k];
            double dv = r.dev(k, c);
            if (debias) dv *= std::sqrt(detail::total_bias_factor(r.statistic, ci.alpha(k, c), r.m[static_cast<std::size_t>(k)], r.n_phase));
            double e = ci.edf(k, c);
            if (has_alpha) {
                // the noise type may only get redder with tau (see the design note)
                a_prev = std::min(a_prev, ci.alpha(k, c));
                if (a_prev != ci.alpha(k, c)) e = edf_as(a_prev, k, e);
            }
            if (tau >= opt.tau_min && tau <= opt.tau_max && std::isfinite(dv) && dv > 0.0 && std::isfinite(e) && e > 0.0) {
                d.tau.push_back(tau);
                d.s2.push_back(dv * dv);
                d.v.push_back(2.0 / e);
                if (r.statistic == Statistic::oadev) d.m.push_back(static_cast<double>(r.m[static_cast<std::size_t>(k)]));
            }
        }
        ALLANINS_CHECK(!d.tau.empty(), "channel ", c, " has no usable point between tau = ", opt.tau_min, " and ",
                       opt.tau_max, " s");
    }
    std::vector<std::string> errors(static_cast<std::size_t>(C));
#if defined(_OPENMP)
#pragma omp parallel for schedule(dynamic) if (C > 1)
#endif
    for (Eigen::Index c = 0; c < C; ++c) {
        // (a channel's error is kept and raised after the loop: an exception must not leave an OpenMP
        //  region; without exceptions the check inside calls the error handler and aborts, as everywhere)
#if ALLANINS_HAS_EXCEPTIONS
        try {
#endif
            detail::fit_channel(pts[static_cast<std::size_t>(c)], r.tau0, r.tau0 * static_cast<double>(r.n_phase - 1), opt, c,
                                out);
#if ALLANINS_HAS_EXCEPTIONS
        } catch (const std::exception& ex) {
            errors[static_cast<std::size_t>(c)] = ex.what();
        }
#endif
    }
    for (const auto& e : errors) ALLANINS_CHECK(e.empty(), e);
    return out;
}

ALLANINS_INLINE double bias_instability_precision(double N, double B, double rate, double duration, double K) {
    ALLANINS_CHECK(std::isfinite(N) && N > 0.0, "N must be positive and finite, got ", N);
    ALLANINS_CHECK(std::isfinite(B) && B > 0.0, "B must be positive and finite, got ", B);
    ALLANINS_CHECK(std::isfinite(K) && K >= 0.0, "K must be non-negative and finite, got ", K);
    ALLANINS_CHECK(std::isfinite(rate) && rate > 0.0, "rate must be positive and finite, got ", rate, " Hz");
    ALLANINS_CHECK(std::isfinite(duration) && duration > 0.0, "duration must be positive and finite, got ", duration, " s");
    const double bins = std::floor(rate * duration / 2.0);
    ALLANINS_CHECK(bins >= 2.0, "a record of ", duration, " s at ", rate, " Hz has fewer than 2 spectral bins");
    const int nt = K > 0.0 ? 3 : 2;
    double info[3][3] = {{0.0}};
    auto add = [&](double k, double count) {
        const double f = k / duration;
        const double t[3] = {N * N, B * B / (2.0 * units::pi * f), K * K / (4.0 * units::pi * units::pi * f * f)};
        const double s = t[0] + t[1] + (nt == 3 ? t[2] : 0.0);
        for (int a = 0; a < nt; ++a)
            for (int b = 0; b < nt; ++b) info[a][b] += count * (t[a] / s) * (t[b] / s);
    };
    constexpr double kExactBins = 4096.0, kGroupRatio = 1.005;
    for (double k = 1.0; k <= std::min(bins, kExactBins); k += 1.0) add(k, 1.0);
    for (double lo = kExactBins + 1.0; lo <= bins;) {
        const double next = std::max(std::floor(lo * kGroupRatio), lo + 1.0), hi = std::min(next, bins + 1.0);
        add(std::sqrt(lo * (hi - 1.0)), hi - lo);  // the geometric middle of the bins lo .. hi - 1
        lo = next;
    }
    // the information on ln B^2 left once the other levels are estimated too (a Schur complement)
    double left = info[1][1] - info[0][1] * info[0][1] / info[0][0];
    if (nt == 3) {
        const double det = info[0][0] * info[2][2] - info[0][2] * info[0][2];
        if (!(det > 0.0)) return std::numeric_limits<double>::infinity();
        const double u = info[0][1], v = info[2][1];
        left = info[1][1] - (u * (info[2][2] * u - info[0][2] * v) + v * (info[0][0] * v - info[0][2] * u)) / det;
    }
    if (!(left > 1e-12 * info[1][1])) return std::numeric_limits<double>::infinity();
    return 0.5 / std::sqrt(left);
}

ALLANINS_INLINE NoiseCoefficients read_slopes(const AllanResult& r, const ConfidenceResult& ci, double min_edf) {
    detail::check_fit_input(r, ci);
    const Eigen::Index C = r.dev.cols();
    NoiseCoefficients out = detail::sized_coefficients(C);
    const double slope_of[kNoiseTerms] = {-1.0, -0.5, 0.0, 0.5, 1.0};
    const double floor_factor = flicker_floor_factor();  // 0.6643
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
        for (int j = 0; j < kNoiseTerms; ++j) {
            out.squared(c, j) = out.value(c, j) * out.value(c, j);
            // the model drawn from the reading: its resolved terms
            out.models[static_cast<std::size_t>(c)].power[j] = out.resolved(c, j) ? out.squared(c, j) : 0.0;
        }
    }
    return out;
}

}  // namespace allanins
