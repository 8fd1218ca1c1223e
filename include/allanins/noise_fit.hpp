#pragma once
/// @file
/// @brief The noise coefficients of an Allan-variance curve, two ways: a composite-model fit with
/// model-error weights, uncertainties and a goodness of fit, and the article's reading of slopes.
///
/// Design note (fit_noise).
/// - Why not plain chi-squared weights. Real sensors are not the five-term model of IEEE Std 952: their
///   output filters bend the first points of the curve, correlated noise makes bumps, tones make
///   oscillations. The first points of a long record carry 1e5 to 1e6 equivalent degrees of freedom,
///   so weights from sampling error alone make a fit follow the points where the model is most wrong.
///   The estimator here is a method of moments on the Allan variance in the spirit of GMWM (Guerrier,
///   Skaloud, Stebler and Victoria-Feser, "Wavelet-variance-based estimation for composite stochastic
///   processes", JASA 108, 2013): a composite model (noise_model.hpp) is matched to the curve with
///   weights that carry model error as well as sampling error.
/// - Weights. The relative residual e_k = s_k^2 / m_k - 1 of point k (measured s_k^2, model m_k) has
///   variance V_k = 2 / nu_k + s_m^2: chi-squared sampling error with the Greenhall-Riley EDF nu_k of
///   confidence.hpp, plus a model-error variance s_m^2 common to the fitted points, estimated from the
///   residuals (the Paule-Mandel moment estimator: sum e_k^2 / V_k = n - p). The weighted non-negative
///   least-squares problem in the squared coefficients is solved by iterative reweighting with the
///   model in the denominator (the quasi-likelihood estimating equation, unbiased where the observed
///   values would bias every coefficient down). The EDF of a point is not allowed to come from a
///   whiter noise type than at a shorter tau (the dominant type only gets redder with tau).
/// - The sensor-filter region. A digital low-pass bends the first points below the white-noise line.
///   Working from the shortest tau, a point is left out while it lies below the model fitted to the
///   points after it by more than 6 % in variance and 3 sampling standard deviations (2 / nu)^(1/2), up
///   to a third of the curve. The excluded range is reported (FitQuality::excluded_short, tau_lo).
///   Points above the model (a tone, quantization) are not the filter's signature and stay in.
/// - Model family and selection. Always the power-law terms Q, N, B (flicker), K, R; then, one at a
///   time, the first-order Gauss-Markov process (correlation time T in [16 tau_lo, tau_hi / 2], at most
///   two) or sinusoid (frequency in [4 / tau_hi, 1 / (2 tau_lo)], at most one) that most lowers the
///   Bayesian information criterion -2 ln L + p ln n of the Gaussian likelihood of the residuals above,
///   admitted when it lowers it by more than kAdmitBic. Shapes are searched on a grid (2 per octave for
///   T, 3 per octave for f) and refined by golden section. A component whose weight ends below 2
///   standard deviations is dropped again.
/// - Resolution of the power-law terms, as before: eliminated one at a time while the least significant
///   fitted term has c_j < 2 sd(c_j), also with any one point left out; resolved terms are sqrt(c_j)
///   +- sd(c_j) / (2 sqrt(c_j)); an eliminated term is a one-sided 95 % bound, the smaller of the
///   unconstrained fit's c_j + 1.645 sd and the curve bound min_k U_k / a_j(tau_k) (U_k the 95 %
///   chi-squared upper limit at point k).
/// - Covariance. The inverse Fisher information of the residual likelihood in the squared coefficients
///   and the logarithms of the shapes, with the variances of the short-tau terms (Q, N) inflated by
///   kCorrelationInflation and those of the long-tau terms and shaped components by kLongTauInflation
///   for the correlation of overlapping octave points (the factors that give 68 % coverage on
///   synthetic records, bench/README_fit.md).
/// - B is what users mean by it: the floor of the fitted model's Allan deviation over the tau range the
///   record supports (the fitted points with at least kFloorMinEdf degrees of freedom), divided by 0.6643, whatever terms make it (flicker, Gauss-Markov processes). Its 1-sigma
///   comes from the covariance above (delta method at the floor). It is resolved when the model is
///   flat there (local log-log slope within kFloorSlopeTolerance = 1/4 of 0: white noise makes at most
///   half of the variance at the floor). Where the curve still falls at the
///   end of the supported range, the floor is beyond it: B is then the model's value there, an upper
///   bound on the floor (in expectation, like read_slopes' bounds), with its 1-sigma, so that
///   value + 1.645 sigma is a 95 % upper bound.
/// - Goodness of fit (FitQuality): the model error s_m, chi-squared per degree of freedom against
///   sampling error alone, and the worst |model / measured - 1| of the deviation with its tau and its
///   size in units of the point's sampling standard deviation. `adequate` says whether every fitted
///   point lies within 15 % or 3 sampling standard deviations of the model.
///
/// Design note (read_slopes): the procedure of the article and of MATLAB's allanvar example.
/// - The local slope of log sigma over log tau is taken by central differences. For Q, N, K, R the
///   points whose slope is within kSlopeTolerance (0.1) of -1, -1/2, +1/2, +1 define a line of that
///   slope (intercept: EDF-weighted mean of the log values), read at the article's tau: Q = line(sqrt 3)
///   (Q = sigma tau / sqrt 3), N = line(1 s) (N = sigma sqrt(tau)), K = line(3 s) (K = sigma sqrt(3/tau)),
///   R = line(sqrt 2) (R = sigma sqrt 2 / tau). B = sigma_min / 0.6643 (sqrt(2 ln 2 / pi)).
/// - Where no point has the slope, the term is unresolved and the value is the smallest coefficient any
///   point implies: each term alone lies below the curve, so this is an upper bound (in expectation).
///   B is resolved only when the minimum is interior (not the first or last point) with a slope within
///   the tolerance.
/// - Only points with at least min_edf (default 5) equivalent degrees of freedom are read: the last
///   points of a curve rest on one or two differences and scatter by factors of 2 or more, which the
///   plain rule (min_edf = 0) reads as slopes and minima. Uncertainties come from the EDF of the
///   best-determined point used, 1/sqrt(2 nu) in relative terms.

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "allanins/allan.hpp"
#include "allanins/config.hpp"
#include "allanins/confidence.hpp"
#include "allanins/errors.hpp"
#include "allanins/noise_model.hpp"
#include "allanins/units.hpp"

namespace allanins {

/// Variance inflation of the fit's covariance for the short-tau terms Q, N (design note).
constexpr double kCorrelationInflation = 2.0;

/// Variance inflation of the long-tau terms B, K, R and of the shaped components (design note).
constexpr double kLongTauInflation = 3.0;

/// One-sided normal quantile of the upper bounds of unresolved fitted terms (95 %).
constexpr double kUpperBoundZ = 1.6448536269514722;

/// Slope tolerance of read_slopes().
constexpr double kSlopeTolerance = 0.1;

/// Default smallest EDF of a point that read_slopes() reads.
constexpr double kReadMinEdf = 5.0;

/// Decrease of the Bayesian information criterion that admits a shaped component (design note).
constexpr double kAdmitBic = 2.0;

/// Largest |log-log slope| of the fitted model's deviation at its floor for B to count as resolved: at
/// -1/4, white noise still makes half of the variance there.
constexpr double kFloorSlopeTolerance = 0.25;

/// Smallest EDF of the points over which the fitted model's floor (B) is sought.
constexpr double kFloorMinEdf = 5.0;

/// @brief How well one channel's fitted model explains its curve (fit_noise only).
struct FitQuality {
    double tau_lo = 0.0;        ///< shortest fitted tau, s
    double tau_hi = 0.0;        ///< longest fitted tau, s
    int points = 0;             ///< number of fitted points
    int excluded_short = 0;     ///< leading points left out as the sensor-filter region (tau < tau_lo)
    double model_error = 0.0;   ///< rms relative error of the model deviation beyond sampling error (s_m / 2)
    double chi2_dof = 0.0;      ///< sum e_k^2 / (2 / nu_k) / (n - p): 1 when sampling error explains the misfit
    double worst_rel = 0.0;     ///< largest |model / measured - 1| of the deviation over the fitted points
    double worst_tau = 0.0;     ///< where it is, s
    double worst_sigma = 0.0;   ///< largest |ln(model / measured)| of the variance, in sampling sigmas (2 / nu)^(1/2)
    double floor_tau = 0.0;     ///< tau of the model's floor (the B point), s
    bool adequate = false;      ///< every fitted point within 15 % or 3 sampling sigmas of the model
};

/// @brief Coefficients per channel, C x 5 (columns Q, N, B, K, R), SI units of the rate input:
/// Q in unit*s (rad, m/s), N in unit*sqrt(s), B in unit, K in unit/sqrt(s), R in unit/s.
/// For fit_noise, B is the floor of the fitted model / 0.6643 (design note); the flicker term itself
/// is in squared(:, 2).
struct NoiseCoefficients {
    Eigen::MatrixXd value;   ///< estimate where resolved, upper bound where not
    Eigen::MatrixXd sigma;   ///< 1-sigma uncertainty (see the design note for unresolved terms)
    Eigen::Matrix<bool, Eigen::Dynamic, Eigen::Dynamic> resolved;  ///< the data determine the term
    Eigen::MatrixXd squared;     ///< fit only: the power-law weights Q^2, N^2, B_flicker^2, K^2, R^2 (may be 0)
    Eigen::MatrixXd squared_sd;  ///< fit only: their standard deviations
    bool fitted = false;     ///< true for fit_noise(), false for read_slopes()
    std::vector<NoiseModel> models;    ///< per channel: the model behind the values (both methods)
    std::vector<FitQuality> quality;   ///< per channel, fit_noise() only

    /// @brief The model's Allan deviation at @p taus (s), T x C.
    /// @throws invalid_argument for a tau that is not positive and finite, or a result without models
    Eigen::MatrixXd adev(const Eigen::Ref<const Eigen::VectorXd>& taus) const {
        ALLANINS_CHECK(!models.empty(), "this NoiseCoefficients carries no model");
        Eigen::MatrixXd out(taus.size(), static_cast<Eigen::Index>(models.size()));
        for (Eigen::Index k = 0; k < taus.size(); ++k)
            for (std::size_t c = 0; c < models.size(); ++c) out(k, static_cast<Eigen::Index>(c)) = models[c].adev(taus[k]);
        return out;
    }
};

/// @brief Options of fit_noise().
struct NoiseFitOptions {
    double tau_min = 0.0;                                    ///< points with tau < tau_min (s) are ignored
    double tau_max = std::numeric_limits<double>::infinity();  ///< points with tau > tau_max (s) are ignored
    int iterations = 8;                                      ///< reweighting passes of the final fit (>= 1)
    bool detect_filter = true;                               ///< find and leave out the sensor-filter region
    int max_gauss_markov = 2;                                ///< Gauss-Markov components admitted at most
    int max_sinusoids = 1;                                   ///< sinusoids admitted at most
};

/// @brief Composite-model fit of each channel of @p r (see the design note).
/// @param r   an oadev (preferably, octave grid) or adev result
/// @param ci  its confidence result (for the EDF of each point)
/// @throws invalid_argument for another statistic, mismatched shapes, or a channel with no usable
///         point in the tau range.
NoiseCoefficients fit_noise(const AllanResult& r, const ConfidenceResult& ci, const NoiseFitOptions& opt = {});

/// @brief The article's reading of the curve's slopes (see the design note), for each channel.
/// @param r   an oadev or adev result (tau grid of at least 3 points)
/// @param ci  its confidence result (for the uncertainties)
/// @param min_edf points with fewer equivalent degrees of freedom are not read (0: every point, the
///        plain article rule)
/// @throws invalid_argument for another statistic, mismatched shapes or fewer than 3 usable points.
NoiseCoefficients read_slopes(const AllanResult& r, const ConfidenceResult& ci, double min_edf = kReadMinEdf);

}  // namespace allanins

#if defined(ALLANINS_HEADER_ONLY)
#include "allanins/impl/noise_fit-inl.hpp"
#endif
