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
///   whiter noise type than at a shorter tau (the dominant type only gets redder with tau), for every
///   statistic the fit takes: a total or Theo point whose type is so replaced gets its own statistic's
///   EDF for the redder type (Theo1's for the Theo points of TheoH). At the long end the identification
///   rests on a few averages; a flicker PM identified there (which no sensor model here has) gave a
///   TheoH point of a 2 h record 794 degrees of freedom instead of 8 (session 10), and that one point
///   took over the fit.
/// - The sensor-filter region. A digital low-pass bends the first points below the white-noise line.
///   Working from the shortest tau, a point is left out while it lies below the model fitted to the
///   points after it by more than 6 % in variance and 3 sampling standard deviations (2 / nu)^(1/2), up
///   to a third of the curve. The excluded range is reported (FitQuality::excluded_short, tau_lo).
///   Points above the model (a tone, quantization) are not the filter's signature and stay in.
///   Past the excluded points the filter still lowers the white noise's Allan variance: for white noise
///   through any filter of finite memory L (unit gain at DC) the variance of a sum of n samples is
///   V(n) = A n - C for n >= L, C = sum_j |j| gamma_j, so AVAR(m) = (4 V(m) - V(2 m)) / (2 m^2)
///   = A / m - 3 C / (2 m^2) exactly (a first-order low-pass of time constant T: N^2 / tau - 3 N^2 T /
///   (2 tau^2), plus terms in e^-tau/T). Where a filter region was found, the fit therefore carries a
///   column -3 / tau^2 with a non-negative weight (NoiseFitOptions::filter_correction) in place of Q: left
///   out, the 1/tau^2 correction is read as a lower N (the low-pass record of
///   tests/python/test_fit_misspecified.py: N 1.8 % low with a claimed 1-sigma of 0.1 %). The
///   correction is not a noise of the sensor: NoiseCoefficients::models do not carry it (their curve is
///   the sensor's noise before its output filter), and Q is then the bound of the signed 1/tau^2 term.
/// - Model family and selection. Always the power-law terms Q, N, B (flicker), K, R; then, one at a
///   time, the first-order Gauss-Markov process (correlation time T in [16 tau_lo, tau_hi / 2], at most
///   two) or sinusoid (frequency in [4 / tau_hi, 1 / (2 tau_lo)], at most one) that most lowers the
///   Bayesian information criterion -2 ln L + p ln n of the Gaussian likelihood of the residuals above,
///   admitted when it lowers it by more than NoiseFitOptions::admit_bic (kAdmitBic = 2) and makes at
///   least a given share of the model's deviation at some fitted point: a sinusoid kComponentEffect
///   (10 %) anywhere, a Gauss-Markov process kGaussMarkovEffect (20 %) at a point with at least
///   kGaussMarkovMinEdf (5) degrees of freedom. Shapes are searched on a grid (2 per octave for T, 3 per
///   octave for f) and refined by golden section.
/// - Calibration of the selection (issue 19). The overlapping octave points are correlated, so the
///   independent-point likelihood overstates the evidence of a smooth bump: with the plain BIC, 29 of
///   120 channel-records of the five-term model got a component. In the likelihood that compares models
///   the sampling variance is therefore taken as kSamplingDispersion x 2 / nu (a quasi-likelihood
///   dispersion; the weights of the fit keep 2 / nu). kSamplingDispersion = 1.75 and kComponentEffect =
///   0.10 were set on simulated records of the five-term model (bench/coverage_fit.py, Table 2 sensors,
///   4 h at 100 Hz and 24 h at 10 Hz, seeds 3000-3039, 480 channel-records: 33 admitted a component,
///   6.9 %; the evaluation seeds 1000-1099, 1200 channel-records: 67, 5.6 %), as the largest values that
///   keep the components ADIS16405 session 1 needs (tests/python/test_realdata.py: gx's 183 s process,
///   the accelerometers' 0.57 Hz tone). Larger dispersions (2 and 3 were tried) or a BIC threshold of 10
///   to 20 with the plain likelihood bring the simulated rate to 0.4-3 % but drop those terms. The
///   threshold holds for octave grids of 15-25 points; a denser grid has more correlated points.
///   The Gauss-Markov processes so admitted were most of the spurious ones (27 of 33 on the calibration
///   seeds), of a weight near the flicker's B and a correlation time of 10-250 s: a bump over the last
///   octaves that the flicker's level makes with sampling error, where a point of 5-10 degrees of
///   freedom has a sampling sd of 25-30 % in deviation. A process must therefore make its share where
///   the points can show it: 20 % at a point with 5 or more degrees of freedom (session 10). On the
///   calibration seeds 15 % there admits a component in 6.2 % of the five-term channel-records, 20 % in
///   4.4 % (21 of 480), and on the evaluation seeds 20 % in 4.25 % (51 of 1200; 67, 5.6 %, before),
///   while ADIS16405 session 1 keeps every component it had (gx's 183 s process, the accelerometers'
///   12.5, 86.6 and 714 s processes and tones; none of them changes). The misspecified records lose
///   little: both processes of the two-process record are found in 42 of 100 (44 before), the one of
///   the one-process record in 82 (85). The sinusoid keeps 10 % at any point: at 15 % on points with
///   5 degrees of freedom the misspecified record's 0.5 Hz tone (16 % of the deviation near 1 s) is
///   lost and its N coverage falls from 0.77 to 0.14.
/// - The correlated likelihood (NoiseFitOptions::correlated_selection, off by default; session 8). The
///   covariance of two overlapping Allan estimates of Gaussian noise is 2 / (N_a N_b) sum_{k,l} C_ab(l-k)^2
///   (C_ab the cross-covariance of the two filters' outputs), by Parseval a frequency integral of
///   S^2 |H_a|^2 |H_b|^2 for the model's spectrum S (detail/avar_correlation.hpp; for white and random-walk
///   rate noise within 0.01 of the exact time-domain sums, tests/cpp/test_noise_fit.cpp). Adjacent
///   octave points correlate by 0.53 (white), 0.69 (flicker), 0.89 (random walk). With it the forward
///   selection is a generalized least-squares fit (whitened by the Cholesky factor of rho o sqrt(v v') +
///   s_m^2 I, rho from the power-law fit) with its exact Gaussian deviance, and the backward elimination
///   above follows. On the calibration seeds 3000-3039 (480 channel-records of the five-term model;
///   bench/selection_sweep.cpp), admit_bic 2 / 4 / 6 / 8 / 10 admit a component in 4.6 / 3.8 / 2.9 /
///   1.5 / 1.5 % of them (the plain selection: 6.9 %), but at every threshold ADIS16405 session 1 loses
///   az's ~700 s Gauss-Markov process and gx's ~180 s one (a 0.0016 Hz tone instead): with neighbouring
///   long-tau points correlated by 0.7-0.9, a bump over two or three octaves is what correlated sampling
///   error makes, and the likelihood no longer tells it from one. So it is not the default, and the 5 %
///   goal of issue 19 is not met by it.
/// - Resolution of the power-law terms: eliminated one at a time while the fit without the term has a
///   BIC less than kKeepTermBic above; resolved when c_j > 2 sd(c_j), also with any one point left out,
///   and when the likelihood pins it: the deviance without the term rises by more than
///   kResolveDeviance (4: its 2-sigma profile interval closes above 0) times the term's variance
///   inflation (the dispersion of correlated points), also with each of the last kResolveLeaveOut points
///   left out. Resolved terms are sqrt(c_j)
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
///   comes from the covariance above (delta method at the floor), and is never below the Cramer-Rao
///   bound bias_instability_precision(N, B, rate, duration, K) of the fitted N, B and K for this record.
///   B is resolved when (a) the model is flat there (local log-log slope within kFloorSlopeTolerance =
///   1/4 of 0: white noise makes at most half of the variance at the floor), (b) the floor is flat:
///   the terms' shares of the model's variance at the floor weighted by the squares of their own local
///   log-log slopes, sum_j share_j s_j^2 (the curvature of ln sigma^2 over ln tau at a minimum of
///   power-law terms), is at most 1 - kBiasFloorShare = 3/4 (the V where white noise meets K gives 1,
///   whatever makes its rising side: a Gauss-Markov process far below its correlation time rises as K;
///   flicker, or a Gauss-Markov process at its peak, gives 0), (c) its relative 1-sigma is below 1/4
///   (its square above 2 sigma), (d) the likelihood rejects the model without the bias terms
///   (flicker, Gauss-Markov processes, sinusoids; not K or R), K and R re-fitted even where they were
///   eliminated (a profile likelihood ratio at B = 0), as above, and (e) where flicker makes at least
///   kFlickerFloorShare of the floor, B's
///   score interval closes below: some B_lo = B e^-x has x >= kResolveZ max(rel. sigma, bound(N, B_lo,
///   K)), the bound taken at B_lo (it grows as B falls). (b) and (d), and K in the bound, are for a
///   floor that K hides (issue 19): at an interior minimum of white noise and a rate random walk the
///   slope is 0 whatever the flicker, and a fit that also tested K (removing K leaves no floor) called
///   B resolved there. 30 min at 100 Hz of N = 0.05 m/s/sqrt(h), B = 2e-4 m/s^2, K = 0.02
///   m/s^2/sqrt(h) (tests/python/test_fit_hidden_floor.py): B was "resolved" at 4.2-4.6 x its truth
///   with a claimed 1-sigma of 3 % in every channel-record, where the bound at the true N, B, K is
///   sd(ln B) = 0.52 (0.13 without K); it is now an upper bound. There the fit made the floor of white
///   noise and K, or of white noise and a Gauss-Markov process of T = 150-220 s standing in for K (K
///   eliminated, so that the likelihood without the component could not take K back). Passing K to
///   the bound alone would not have caught it: the bound taken at the floor's B (as if flicker made it
///   all) is 4 %. 3/4, not the 1/2 that (a) allows white noise at the end of the range: ADIS16405
///   session 1's gz floor (tests/python/test_realdata.py) is 44 % flicker, the rest white noise and K.
///   kResolveZ = 2.5, not 2: ln B from a few flicker bins has a heavy upper tail, and at 2 the 24 h
///   Table 2 gyros were "resolved" at 1.9 x their B in 5 % of records. (f) The floor must be pinned
///   whatever makes it: where the likelihood does not reject a Gauss-Markov process in flicker's place
///   (K and R free; its deviance at most kResolveDeviance x kLongTauInflation above the fit's), with
///   s = the fit's relative 1-sigma of the floor, s_alt the alternative's (delta method at its own
///   floor) and d = |ln(B_alt / B)|, B stays resolved only if sqrt(max(s, s_alt)^2 + d^2) <
///   kBiasResolvedRelSd; B's 1-sigma, resolved or not, is then sqrt((1 - w) s^2 + w (s_alt^2 + d^2)),
///   w the alternative's BIC weight 1 / (1 + exp(dBIC / 2)) (the spread about B under the average of
///   the two models), never below s (an unresolved B's bound is raised to the curve's as below). On the
///   records of white noise, one or two Gauss-Markov processes and K (bench/coverage_fit.py), B was
///   "resolved" in 20 and 52 of 100 records at 1.2-1.8 x the true floor with a claimed 1-sigma of
///   9-12 % (68 % coverage 0.10 and 0.06): the fit had read the process's falling tail and a high last
///   point as a flat flicker floor, and the process, in flicker's place, fits as well (often better).
///   With (f) they are 2 and 2 of 100. The cost falls on short flicker floors, which a process can
///   imitate over a decade: the Table 2 accelerometers' 4 h records keep B in 260 of 300
///   channel-records (292 before, 68 % coverage 0.70 -> 0.73), the 24 h ones in 300 of 300, the 30 min
///   records of tests/python/test_fit_hidden_floor.py without K in 24 of 60 (42 before), the rest
///   unresolved with upper bounds that hold; ADIS16405 session 1 keeps all five (session 11;
///   bench/README_fit.md). No threshold is new: the likelihood's and the resolution's own.
///   Where the curve still falls at the
///   end of the supported range, the floor is beyond it: B is then the model's value there, an upper
///   bound on the floor (in expectation, like read_slopes' bounds), with its 1-sigma, so that
///   value + 1.645 sigma is a 95 % upper bound. That 1-sigma is raised, where needed, until the bound
///   also holds the curve's own: min_k U_k / 0.6643 over the fitted points with at least kFloorMinEdf
///   degrees of freedom (U_k the 95 % chi-squared upper limit of the deviation at point k; no term lies
///   above the curve, and flicker's deviation is 0.6643 B at every tau). The model alone bounded the
///   true floor in 0.99-1.00 of the unresolved five-term channel-records but in only 0.74 and 0.60 of
///   the one- and two-process records and 0.88-0.90 of the other misspecified ones
///   (bench/coverage_fit.py's cases), where a process or K took part of the floor; with the curve's
///   bound, 0.94-1.00 in every case (session 10; bench/README_fit.md), at a median cost of 3-30 % in
///   the bound.
/// - Goodness of fit (FitQuality): the model error s_m, chi-squared per degree of freedom against
///   sampling error alone, and the worst |model / measured - 1| of the deviation with its tau and its
///   size in units of the point's sampling standard deviation. `adequate` says whether every fitted
///   point lies within 15 % or 3 sampling standard deviations of the model, and no run of kRunPoints (3)
///   or more consecutive points lies 15 % or more below the model's deviation where the run as a whole
///   is unlikely under the model: each point's probability of lying that low is the exact chi-squared
///   one, P(chi2_nu <= nu s^2 / m), and Fisher's combination -2 sum ln p of the run, chi-squared with
///   2 k degrees of freedom for k independent points, must not exceed its 1 - kRunLevel (95 %) quantile.
///   This catches a model that keeps rising where the curve levels off, whose points, each with its few
///   degrees of freedom, pass one at a time. The rule before (the run's summed log excess above 3 normal
///   sigmas, a 0.1 % level) let a run of 13-27 degrees of freedom overshot by 15-66 % through; the exact
///   law matters at low EDF, where the normal law of ln s^2 misplaces the lower tail
///   (tests/python/test_fit_adequacy.py builds a case the rule must catch and checks it with scipy). On the
///   five-term records of the calibration seeds (bench/coverage_fit.py, seeds 3000-3039, 480
///   channel-records) 25 are not adequate (5.2 %, about the rule's level; 10 with the rule before).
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
#include "allanins/total.hpp"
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

/// Factor on the sampling variance 2 / nu of each point in the fit's likelihood: the overlapping octave
/// points are correlated, so their residuals carry less evidence than independent ones (design note).
constexpr double kSamplingDispersion = 1.75;

/// Decrease of the Bayesian information criterion that admits a shaped component (design note).
constexpr double kAdmitBic = 2.0;

/// Smallest share of the model's deviation that a sinusoid must make at some fitted point to be
/// admitted (design note).
constexpr double kComponentEffect = 0.10;

/// Smallest share of the model's deviation that a Gauss-Markov process must make at some fitted point
/// with at least kGaussMarkovMinEdf degrees of freedom to be admitted (design note).
constexpr double kGaussMarkovEffect = 0.20;

/// Smallest EDF of the points at which a Gauss-Markov process's share is counted (design note).
constexpr double kGaussMarkovMinEdf = 5.0;

/// Increase of the Bayesian information criterion without a power-law term that keeps it in the model.
constexpr double kKeepTermBic = 2.0;

/// Deviance (-2 ln L) increase without a term that the likelihood must show for the term to be
/// resolved: its profile-likelihood interval at 2 sigma closes above zero (design note).
constexpr double kResolveDeviance = 4.0;

/// Standard deviations of B's score interval whose closing below makes a flicker floor resolved (design
/// note: ln B from a few flicker-dominated bins has a heavier upper tail than the normal law).
constexpr double kResolveZ = 2.5;

/// Smallest share of the model's variance at the floor that flicker must make for B's interval to be the
/// flicker level's (a floor of white noise and a rate random walk has the Wald interval alone).
constexpr double kFlickerFloorShare = 0.25;

/// Smallest flat share of the model's variance at the floor for B to be resolved: 1 - sum_j share_j s_j^2
/// over the terms' local log-log slopes s_j (design note); the minimum of white noise and a rate random
/// walk alone has none. At 1/4 a power-law floor reads at most twice the flicker's own.
constexpr double kBiasFloorShare = 0.25;

/// Lowest ln(B_lo / B) searched for the lower end of B's interval (B_lo = 5 % of B): below, it is open.
constexpr double kBiasLowestLog = 3.0;

/// The last points of a curve, each left out in turn, with which the likelihood must still pin a
/// resolved term.
constexpr int kResolveLeaveOut = 3;

/// Goodness of fit: a run of at least kRunPoints consecutive points that the model's deviation exceeds
/// by kRunExcess or more, and whose lying that low has a combined probability (Fisher's method on each
/// point's chi-squared probability) below kRunLevel under the model, makes a fit not adequate.
constexpr int kRunPoints = 3;
constexpr double kRunExcess = 0.15;
constexpr double kRunLevel = 0.05;

/// Largest |log-log slope| of the fitted model's deviation at its floor for B to count as resolved: at
/// -1/4, white noise still makes half of the variance there.
constexpr double kFloorSlopeTolerance = 0.25;

/// Largest relative 1-sigma of a resolved B (its square above 2 sigma).
constexpr double kBiasResolvedRelSd = 0.25;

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
    double admit_bic = kAdmitBic;                            ///< BIC decrease that admits a component (design note)
    /// an oadev result: choose the components by the likelihood of its correlated points (design note:
    /// not the default, it drops components that real records need); false: as independent points with
    /// the dispersion kSamplingDispersion
    bool correlated_selection = false;
    /// past a detected filter region, fit the filter's correction -N^2 kappa / tau^2 in place of Q (design note)
    bool filter_correction = true;
    /// a totdev or theo1 result carries SP 1065's bias correction (stability() with bias_correction = true);
    /// false: its plain values, whose expectation the fit converts to the Allan variance's
    bool bias_corrected = false;
};

/// @brief Composite-model fit of each channel of @p r (see the design note).
/// @param r   an oadev (preferably, octave grid) or adev result; or a result of stability() (total.hpp)
///            whose expectation is the Allan variance at its tau, each point weighed by its own EDF:
///            theobr and theoh (bias-removed; theoh's Allan part is oadev), totdev and theo1 (their
///            plain values times SP 1065's bias factor for the point's noise type, the one
///            stability() applies with bias_correction, unless opt.bias_corrected says it is applied)
/// @param ci  its confidence result (for the EDF of each point; and the noise type of each point, which
///            totdev and theo1 need unless opt.bias_corrected)
/// @throws invalid_argument for another statistic, mismatched shapes, a plain totdev or theo1 result
///         without its noise types, or a channel with no usable point in the tau range.
NoiseCoefficients fit_noise(const AllanResult& r, const ConfidenceResult& ci, const NoiseFitOptions& opt = {});

/// @brief fit_noise() of a statistic with its intervals (deviation_with_confidence(), stability(),
/// deviation_segments()), in one object: the result says itself whether its values carry the bias
/// correction (AllanResult::bias_corrected), which replaces @p opt's bias_corrected.
/// @throws invalid_argument as fit_noise(r, ci, opt), and for a result without intervals (its EDF).
inline NoiseCoefficients fit_noise(const DeviationWithConfidence& r, NoiseFitOptions opt = {}) {
    ALLANINS_CHECK(r.confidence.edf.size() > 0, "the ", name(r.result.statistic),
                   " result carries no intervals (EDF): compute it with its confidence level set");
    opt.bias_corrected = r.result.bias_corrected;
    return fit_noise(r.result, r.confidence, opt);
}

/// @brief Cramer-Rao bound on sd(ln B) of the bias instability from a static record: no unbiased
/// estimator does better on average (python/allanins/planning.py documents the derivation).
///
/// Whittle likelihood of the periodogram at f_k = k / T (k = 1 .. floor(rate T / 2)), two-sided rate PSD
/// S(f) = N^2 + B^2 / (2 pi f) + K^2 / (4 pi^2 f^2); the information on the log-levels is
/// I_jl = sum_k x_j(f_k) x_l(f_k), x_j the share of term j; N (and K when > 0) are nuisance parameters, so
/// sd(ln B) = sqrt((I^-1)_BB) / 2. The first 65536 bins are summed one by one, the rest in geometric
/// groups of ratio 1.005 (the shares are smooth in log f).
/// @param N  white rate noise, u sqrt(s) (> 0);  @param B  bias instability, u (> 0)
/// @param rate  sample rate, Hz;  @param duration  record length, s;  @param K  rate random walk, u / sqrt(s) (>= 0)
/// @return sd(ln B); infinity where the other terms explain the spectrum wherever flicker shows
/// @throws invalid_argument for a coefficient, rate or duration that is not positive and finite, or a
///         record with fewer than 2 spectral bins
double bias_instability_precision(double N, double B, double rate, double duration, double K = 0.0);

/// @brief The article's reading of the curve's slopes (see the design note), for each channel.
/// @param r   an oadev or adev result (tau grid of at least 3 points)
/// @param ci  its confidence result (for the uncertainties)
/// @param min_edf points with fewer equivalent degrees of freedom are not read (0: every point, the
///        plain article rule)
/// @throws invalid_argument for another statistic, mismatched shapes or fewer than 3 usable points.
NoiseCoefficients read_slopes(const AllanResult& r, const ConfidenceResult& ci, double min_edf = kReadMinEdf);

/// @brief read_slopes() of a statistic with its intervals in one object (see fit_noise() of one).
/// @throws invalid_argument as read_slopes(r, ci, min_edf), and for a result without intervals.
inline NoiseCoefficients read_slopes(const DeviationWithConfidence& r, double min_edf = kReadMinEdf) {
    ALLANINS_CHECK(r.confidence.edf.size() > 0, "the ", name(r.result.statistic),
                   " result carries no intervals (EDF): compute it with its confidence level set");
    return read_slopes(r.result, r.confidence, min_edf);
}

}  // namespace allanins

#if defined(ALLANINS_HEADER_ONLY)
#include "allanins/impl/noise_fit-inl.hpp"
#endif
