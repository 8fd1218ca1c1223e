// Noise-coefficient fit and slope reading: exact model curves (closed forms), synthetic white noise
// and random walks generated here, resolution flags and bounds, input checks.
#include <gtest/gtest.h>

#include <allanins/detail/avar_correlation.hpp>
#include <allanins/detail/chi2.hpp>
#include <allanins/noise_fit.hpp>
#include <allanins/segments.hpp>

#include "expect_throw.hpp"
#include "model_curve.hpp"
#include "white_rates.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <utility>
#include <vector>

namespace {

using allanins::DataType;
using allanins::Statistic;
using allanins_test::Coef;

using allanins_test::exact_dev;
using allanins_test::exact_floor_b;
using allanins_test::model_curve;

TEST(NoiseFit, RecoversEveryTermOfAnExactCurve) {
    Coef q;
    q << 1e-3, 2e-3, 5e-4, 3e-5, 1e-6;  // every term dominates somewhere on 0.01 s .. 1.5 h
    auto [r, ci] = model_curve({q}, 1440001, 100.0);
    const auto f = allanins::fit_noise(r, ci);
    // an exact curve: no point is left out, no component is added, the model error is nil
    EXPECT_EQ(f.quality[0].excluded_short, 0);
    EXPECT_TRUE(f.models[0].components.empty());
    EXPECT_LT(f.quality[0].worst_rel, 1e-6);
    EXPECT_TRUE(f.quality[0].adequate);
    for (int j = 0; j < 5; ++j) {
        EXPECT_TRUE(f.resolved(0, j)) << "term " << j;
        EXPECT_NEAR(std::sqrt(f.squared(0, j)), q[j], 1e-6 * q[j]) << "term " << j;
        EXPECT_GT(f.sigma(0, j), 0.0);
        if (j != 2) {
            EXPECT_NEAR(f.value(0, j), q[j], 1e-6 * q[j]) << "term " << j;
            EXPECT_LT(f.sigma(0, j), 0.2 * q[j]) << "term " << j;
        }
    }
    // B is the floor of the curve over the fitted range / 0.6643, above the flicker coefficient
    const double b_floor = exact_floor_b(q, r.taus[0], r.taus[r.taus.size() - 1]);
    EXPECT_NEAR(f.value(0, 2), b_floor, 1e-6 * b_floor);
    EXPECT_GT(f.value(0, 2), q[2]);
    EXPECT_LT(f.sigma(0, 2), 0.2 * b_floor);
    // the model's curve is the exact one at any tau in the range
    Eigen::VectorXd t(3);
    t << 0.05, 7.0, 900.0;
    const Eigen::MatrixXd a = f.adev(t);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(a(k, 0), exact_dev(q, t[k]), 1e-6 * exact_dev(q, t[k]));
}

// Q and the filter's correction are one signed 1/tau^2 term. On a curve that quantization makes fall as
// 1/tau over three decades, with its first point bent 15 % low as an output filter bends it, the filter
// region is found and left out, and the fit must keep Q (the correction in Q's place, whose weight cannot
// be negative, left a model 18 times the curve on such a curve).
TEST(NoiseFit, QuantizationPastABentFirstPointKeepsQ) {
    Coef q;
    q << 2e-3, 4e-5, 2e-6, 0.0, 0.0;  // Q meets N near 7 s, the floor near 40 s
    auto [r, ci] = model_curve({q}, 5760001, 400.0);
    r.dev(0, 0) *= 0.85;
    const auto f = allanins::fit_noise(r, ci);
    EXPECT_GE(f.quality[0].excluded_short, 1);
    EXPECT_TRUE(f.resolved(0, 0));
    EXPECT_NEAR(f.value(0, 0), q[0], 0.02 * q[0]);
    EXPECT_NEAR(f.value(0, 1), q[1], 0.02 * q[1]);
    EXPECT_LT(f.quality[0].worst_rel, 0.02);
    EXPECT_TRUE(f.quality[0].adequate);
}

// The correlated selection (NoiseFitOptions::correlated_selection: the generalized least squares over the
// covariance of the overlapping estimates): on an exact curve the correlated residuals are nil, so it must
// give the plain fit's coefficients; on the exact curve of white noise, a rate random walk and one
// Gauss-Markov process it must find that process, with its correlation time.
TEST(NoiseFit, CorrelatedSelectionOnExactCurves) {
    Coef q;
    q << 1e-3, 2e-3, 5e-4, 3e-5, 1e-6;
    auto [r, ci] = model_curve({q}, 1440001, 100.0);
    allanins::NoiseFitOptions opt;
    opt.correlated_selection = true;
    const auto g = allanins::fit_noise(r, ci, opt);
    const auto f = allanins::fit_noise(r, ci);
    EXPECT_TRUE(g.models[0].components.empty());
    EXPECT_LT(g.quality[0].worst_rel, 1e-6);
    for (int j = 0; j < 5; ++j) {
        EXPECT_NEAR(std::sqrt(g.squared(0, j)), q[j], 1e-6 * q[j]) << "term " << j;
        EXPECT_NEAR(g.value(0, j), f.value(0, j), 1e-6 * f.value(0, j)) << "term " << j;
        EXPECT_EQ(g.resolved(0, j), f.resolved(0, j)) << "term " << j;
    }

    // white noise 1e-3 unit/sqrt(s), K 1e-5 unit/s/sqrt(s), a process of sigma 2e-4 and T = 30 s
    allanins::NoiseModel truth;
    truth.power << 0.0, 1e-6, 0.0, 1e-10, 0.0;
    allanins::NoiseComponent gm;
    gm.weight = 4e-8;
    gm.shape = 30.0;
    truth.components.push_back(gm);
    for (Eigen::Index k = 0; k < r.taus.size(); ++k) r.dev(k, 0) = truth.adev(r.taus[k]);
    const auto h = allanins::fit_noise(r, ci, opt);
    ASSERT_EQ(h.models[0].components.size(), 1u);
    EXPECT_EQ(h.models[0].components[0].kind, allanins::ComponentKind::gauss_markov);
    EXPECT_NEAR(h.models[0].components[0].shape, 30.0, 0.3);
    EXPECT_NEAR(h.models[0].components[0].weight, 4e-8, 4e-10);
    EXPECT_NEAR(h.value(0, 1), 1e-3, 1e-8);
    // (the correlation time comes from a golden-section search between grid points: not to the last digit)
    EXPECT_LT(h.quality[0].worst_rel, 1e-3);
}

TEST(NoiseFit, AbsentTermsAreBoundsNeverNaN) {
    Coef q;
    q << 0.0, 2e-3, 0.0, 0.0, 0.0;  // white rate noise only
    auto [r, ci] = model_curve({q, 2.0 * q}, 1440001);
    const auto f = allanins::fit_noise(r, ci);
    for (int c = 0; c < 2; ++c) {
        EXPECT_TRUE(f.resolved(c, 1));
        EXPECT_NEAR(f.value(c, 1), (c + 1) * 2e-3, 1e-9);
        for (int j : {0, 2, 3, 4}) {
            EXPECT_FALSE(f.resolved(c, j)) << "term " << j;
            EXPECT_TRUE(std::isfinite(f.value(c, j)) && f.value(c, j) > 0.0) << "term " << j;
            EXPECT_TRUE(std::isfinite(f.sigma(c, j))) << "term " << j;
        }
    }
    // the bound on B is of the size that the last points allow: below N / sqrt(tau_max) / 0.6643 x a few
    const double tau_max = r.taus[r.taus.size() - 1];
    EXPECT_LT(f.value(0, 2), 3.0 * 2e-3 / std::sqrt(tau_max) / 0.6643);
}

// The exact covariance of two overlapping Allan variance estimates of Gaussian noise, in the time
// domain: a_k = sum_s w_s g_a(s - k) for white innovations w, so C_ab(d) = sum_u g_a(u) g_b(u - d) and
// Cov(mean_k a_k^2, mean_l b_l^2) = 2 / (N_a N_b) sum_{k, l} C_ab(l - k)^2 with the finite counts of
// pairs at each lag. g is the half-difference of two m-means for white rate noise, and its reversed
// running sum for a random walk of the rate.
std::vector<double> allan_kernel(int m, bool walk) {
    std::vector<double> h(2 * static_cast<std::size_t>(m));
    for (int t = 0; t < 2 * m; ++t) h[static_cast<std::size_t>(t)] = (t < m ? -1.0 : 1.0) / (m * std::sqrt(2.0));
    if (!walk) return h;
    std::vector<double> g(h.size(), 0.0);
    double run = 0.0;
    for (int u = 2 * m - 1; u >= 0; --u) g[static_cast<std::size_t>(u)] = (run += h[static_cast<std::size_t>(u)]);
    return g;
}

double exact_avar_covariance(int ma, int mb, int samples, double white, double walk) {
    const int na = samples - 2 * ma + 1, nb = samples - 2 * mb + 1;
    double sum = 0.0;
    for (int d = -2 * mb; d <= 2 * ma; ++d) {
        double cab = 0.0;
        for (bool w : {false, true}) {
            const auto ga = allan_kernel(ma, w), gb = allan_kernel(mb, w);
            double s = 0.0;
            for (int u = 0; u < static_cast<int>(ga.size()); ++u)
                if (u - d >= 0 && u - d < static_cast<int>(gb.size()))
                    s += ga[static_cast<std::size_t>(u)] * gb[static_cast<std::size_t>(u - d)];
            cab += (w ? walk : white) * s;
        }
        // pairs (k, l = k + d) with 0 <= k < na, 0 <= l < nb
        const int count = std::max(0, std::min(na, nb - d) - std::max(0, -d));
        sum += count * cab * cab;
    }
    return 2.0 * sum / (static_cast<double>(na) * nb);
}

TEST(AvarCorrelation, MatchesTheExactCovarianceOfWhiteAndRandomWalkRateNoise) {
    const int samples = 20000;
    const std::vector<double> m = {2, 4, 8, 16, 32, 64};
    // unit sample period: white rate noise of variance N^2 per sample, a random walk of step K per sample
    for (const auto& [n2, k2] : std::vector<std::pair<double, double>>{{1.0, 0.0}, {0.0, 1.0}, {1.0, 3.0 / 256.0}}) {
        const double c[4] = {0.0, n2, 0.0, k2};
        const Eigen::MatrixXd rho = allanins::detail::avar_correlation(m, samples + 1.0, c, 1.0);
        for (std::size_t a = 0; a < m.size(); ++a)
            for (std::size_t b = a + 1; b < m.size(); ++b) {
                const int ma = static_cast<int>(m[a]), mb = static_cast<int>(m[b]);
                const double exact = exact_avar_covariance(ma, mb, samples, n2, k2) /
                                     std::sqrt(exact_avar_covariance(ma, ma, samples, n2, k2) *
                                               exact_avar_covariance(mb, mb, samples, n2, k2));
                EXPECT_NEAR(rho(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(b)), exact, 0.01)
                    << "N^2 " << n2 << " K^2 " << k2 << " m " << ma << ", " << mb;
            }
    }
}

// White rate noise through a first-order low-pass (y_k = phi y_{k-1} + (1 - phi) w_k, time constant T)
// and a rate random walk: the exact Allan variance from the autocovariance gamma_j = g0 phi^|j| of the
// filtered noise, AVAR(m) = (4 V(m) - V(2 m)) / (2 m^2) with V(n) = sum_{|j| < n} (n - |j|) gamma_j.
TEST(NoiseFit, TheOutputFiltersCorrectionKeepsNUnbiased) {
    const double tau0 = 0.01, T = 0.02, N = 0.05, K = 1e-4, phi = std::exp(-tau0 / T);
    const double g0 = N * N / tau0 * (1.0 - phi) / (1.0 + phi);
    auto V = [&](std::int64_t n) {
        double v = static_cast<double>(n) * g0, p = 1.0;
        for (std::int64_t j = 1; j < n; ++j) v += 2.0 * static_cast<double>(n - j) * g0 * (p *= phi);
        return v;
    };
    Coef q;
    q << 0.0, N, 0.0, K, 0.0;
    auto [r, ci] = model_curve({q}, 1000001);
    for (Eigen::Index k = 0; k < r.taus.size(); ++k) {
        const auto m = r.m[static_cast<std::size_t>(k)];
        const double md = static_cast<double>(m);
        r.dev(k, 0) = std::sqrt((4.0 * V(m) - V(2 * m)) / (2.0 * md * md) + K * K * tau0 * (2.0 * md * md + 1.0) / (6.0 * md));
    }
    const auto f = allanins::fit_noise(r, ci);
    EXPECT_GE(f.quality[0].excluded_short, 2);
    EXPECT_NEAR(f.value(0, 1), N, 2e-3 * N);
    // without the correction the filter's -3 N^2 T / (2 tau^2) is read as a lower N
    allanins::NoiseFitOptions plain;
    plain.filter_correction = false;
    EXPECT_LT(allanins::fit_noise(r, ci, plain).value(0, 1), 0.99 * N);
}

TEST(NoiseFit, RejectsOtherStatisticsAndShapes) {
    Coef q;
    q << 0.0, 1e-3, 0.0, 0.0, 0.0;
    auto [r, ci] = model_curve({q}, 100001);
    allanins::AllanResult rm = r;
    rm.statistic = Statistic::mdev;
    EXPECT_THROW(allanins::fit_noise(rm, ci), allanins::invalid_argument);
    EXPECT_THROW(allanins::read_slopes(rm, ci), allanins::invalid_argument);
    allanins::ConfidenceResult bad = ci;
    bad.edf.resize(2, 1);
    EXPECT_THROW(allanins::fit_noise(r, bad), allanins::invalid_argument);
    allanins::NoiseFitOptions opt;
    opt.tau_min = 1e6;
    EXPECT_THROW(allanins::fit_noise(r, ci, opt), allanins::invalid_argument);
}

// The Cramer-Rao bound on sd(ln B), written out here for a short record: the 2 x 2 information matrix of
// the log-levels of white noise and flicker over the 64 periodogram bins, inverted by hand.
TEST(BiasInstabilityPrecision, ExactSumOfAShortRecord) {
    const double N = 2e-3, B = 5e-4, rate = 1.0, T = 128.0, pi = 3.14159265358979323846;
    double i00 = 0.0, i01 = 0.0, i11 = 0.0;
    for (int k = 1; k <= 64; ++k) {
        const double w = N * N, fl = B * B / (2.0 * pi * k / T), s = w + fl;
        i00 += (w / s) * (w / s);
        i01 += (w / s) * (fl / s);
        i11 += (fl / s) * (fl / s);
    }
    const double want = 0.5 * std::sqrt(i00 / (i00 * i11 - i01 * i01));
    EXPECT_NEAR(allanins::bias_instability_precision(N, B, rate, T), want, 1e-12 * want);
    // rate random walk takes its share of the information: the bound only grows
    EXPECT_GT(allanins::bias_instability_precision(N, B, rate, T, 1e-5), want);
}

// With T f_c >> 1 (f_c = B^2 / (2 pi N^2)) the bound tends to 1 / (2 sqrt(T f_c)); the grouped bins
// (beyond 65536) keep it there.
TEST(BiasInstabilityPrecision, AsymptoteOfManyFlickerBins) {
    const double N = 1e-3, B = 1e-3, fc = B * B / (2.0 * 3.14159265358979323846 * N * N);
    for (double c : {400.0, 1600.0}) {
        const double sd = allanins::bias_instability_precision(N, B, 2e5 * fc, c / fc);
        EXPECT_NEAR(sd, 0.5 / std::sqrt(c), 2.0 / c * 0.5 / std::sqrt(c));
    }
    EXPECT_THROW(allanins::bias_instability_precision(0.0, B, 1.0, 100.0), allanins::invalid_argument);
    EXPECT_THROW(allanins::bias_instability_precision(N, B, 1.0, 3.0), allanins::invalid_argument);
    EXPECT_THROW(allanins::bias_instability_precision(N, B, 1.0, 100.0, -1.0), allanins::invalid_argument);
}

// The fit never claims a B more precise than the bound allows for its N, B and record length, even on
// an exact curve (whose sampling error the EDF alone would make tiny).
TEST(NoiseFit, BiasInstabilitySigmaNotBelowTheBound) {
    Coef q;
    q << 0.0, 2e-3, 1e-4, 0.0, 0.0;  // flicker shows below f_c = 4e-4 Hz: 5.8 bins of a 4 h record
    const std::int64_t n = 1440001;
    auto [r, ci] = model_curve({q}, n);
    const auto f = allanins::fit_noise(r, ci);
    const double crb = allanins::bias_instability_precision(f.value(0, 1), f.value(0, 2), 100.0, (n - 1) * 0.01);
    EXPECT_GE(f.sigma(0, 2), crb * f.value(0, 2) * (1.0 - 1e-12));
    // the exact curve's own (sampling) uncertainty is far smaller: the bound is what is claimed, unless B
    // is unresolved and the 95 % upper bound value + 1.645 sigma must also hold the curve's own bound on
    // the floor (the lowest 95 % chi-squared upper limit of a fitted point with 5 or more EDF / 0.6643)
    EXPECT_GT(crb, 0.1);
    double curve = std::numeric_limits<double>::infinity();
    for (Eigen::Index k = 0; k < r.taus.size(); ++k) {
        const double nu = ci.edf(k, 0);
        if (r.taus[k] < f.quality[0].tau_lo || nu < 5.0) continue;
        curve = std::min(curve, r.dev(k, 0) * std::sqrt(nu / allanins::detail::chi2_quantile(0.05, nu)));
    }
    curve /= std::sqrt(2.0 * std::log(2.0) / 3.14159265358979323846);
    const double z = allanins::kUpperBoundZ;
    const double want = f.resolved(0, 2) ? crb * f.value(0, 2) : std::max(crb * f.value(0, 2), (curve - f.value(0, 2)) / z);
    EXPECT_NEAR(f.sigma(0, 2), want, 2e-3 * want);
}

template <typename Scalar>
class NoiseFitTyped : public ::testing::Test {};
using Scalars = ::testing::Types<float, double>;
TYPED_TEST_SUITE(NoiseFitTyped, Scalars);

// White rate noise N plus a rate random walk K, generated here at 100 Hz: the fit must find N within
// its uncertainty and account for the long-tau rise, and the reading of slopes N within a few percent.
TYPED_TEST(NoiseFitTyped, WhiteNoiseAndRandomWalk) {
    const double rate = 100.0, N = 2e-3, K = 2e-5;
    const Eigen::Index n = 1 << 20;
    std::mt19937_64 gen(42);
    std::normal_distribution<double> g(0.0, 1.0);
    Eigen::Matrix<TypeParam, Eigen::Dynamic, 1> y(n);
    double w = 0.0;
    const double tau0 = 1.0 / rate;
    for (Eigen::Index i = 0; i < n; ++i) {
        // tick average of a Wiener rate of intensity K^2 (end value and average drawn jointly)
        const double a = g(gen), b = g(gen);
        const double avg = w + K * std::sqrt(tau0) * (0.5 * a + b / std::sqrt(12.0));
        w += K * std::sqrt(tau0) * a;
        y[i] = static_cast<TypeParam>(N / std::sqrt(tau0) * g(gen) + avg);
    }
    const auto r = allanins::oadev(y, rate);
    const auto ci = allanins::confidence(r, y, DataType::rate);
    const auto f = allanins::fit_noise(r, ci);
    ASSERT_TRUE(f.resolved(0, 1));
    EXPECT_NEAR(f.value(0, 1), N, 4.0 * f.sigma(0, 1) + 1e-3 * N);
    // the long-tau rise: over a few independent long-tau points one random walk of the rate can look
    // like a ramp or a slow Gauss-Markov process, so K may be left unresolved; then its 95 % bound must
    // hold the truth
    if (f.resolved(0, 3)) {
        EXPECT_NEAR(f.value(0, 3), K, 3.0 * f.sigma(0, 3));
    } else {
        EXPECT_GE(f.value(0, 3), K);
    }
    // white noise and a rate random walk make a minimum, 2 N K / sqrt(3) in variance at tau = sqrt(3) N / K
    // (= 173 s here, inside the 5243 s record), but no bias instability (issue 19: a floor that K hides):
    // B is not resolved, its value that minimum / 0.6643, an upper bound on a flicker floor
    const double ff = std::sqrt(2.0 * std::log(2.0) / 3.14159265358979323846);
    const double b_floor = std::sqrt(2.0 * N * K / std::sqrt(3.0)) / ff;
    EXPECT_FALSE(f.resolved(0, 2));
    EXPECT_NEAR(f.value(0, 2), b_floor, std::max(3.0 * f.sigma(0, 2), 0.1 * b_floor));
    EXPECT_NEAR(f.quality[0].floor_tau, std::sqrt(3.0) * N / K, 0.5 * std::sqrt(3.0) * N / K);
    const auto s = allanins::read_slopes(r, ci);
    EXPECT_TRUE(s.resolved(0, 1));
    EXPECT_NEAR(s.value(0, 1), N, 0.02 * N);
}

TEST(ReadSlopes, ArticleRulesOnAnExactCurve) {
    Coef q;
    q << 0.0, 1e-3, 1e-4, 1e-6, 0.0;
    auto [r, ci] = model_curve({q}, 1440001);
    const auto s = allanins::read_slopes(r, ci);
    // B = sigma_min / 0.6643 (above the true B: the other terms add at the minimum)
    const double floor_factor = std::sqrt(2.0 * std::log(2.0) / 3.14159265358979323846);
    EXPECT_NEAR(s.value(0, 2), r.dev.col(0).minCoeff() / floor_factor, 1e-12);
    EXPECT_GT(s.value(0, 2), q[2]);
    EXPECT_TRUE(s.resolved(0, 2));
    // N on the -1/2 line at 1 s; K on the +1/2 line at 3 s
    EXPECT_TRUE(s.resolved(0, 1));
    EXPECT_NEAR(s.value(0, 1), q[1], 0.03 * q[1]);
    // Q never has its slope: an upper bound from the first point
    EXPECT_FALSE(s.resolved(0, 0));
    EXPECT_NEAR(s.value(0, 0), r.dev(0, 0) * r.taus[0] / std::sqrt(3.0), 1e-12);
}

}  // namespace

// One type across the calls: the segmented result (segments.hpp) is a DeviationWithConfidence that records
// its rate and data type, and fit_noise / read_slopes of it are those of its two parts; with_confidence()
// reads the data type the result records, giving deviation_with_confidence()'s intervals. (Here rather
// than in test_segments, so that one program, not two, compiles the fit in the headers-only build.)
TEST(NoiseFit, ASegmentedResultCarriesItsRateAndDataTypeAndFeedsTheFitAsOneObject) {
    const Eigen::VectorXd y = allanins_test::white_rates(60'000, 17);
    const std::vector<allanins::Segment> segs = {{0, 25'000}, {25'100, 60'000}};
    const allanins::SegmentedDeviation r = allanins::deviation_segments(Statistic::oadev, y, 99.0, segs,
                                                                         DataType::increment);
    EXPECT_EQ(r.result.data_type, DataType::increment);
    EXPECT_EQ(r.result.rate, 99.0);
    EXPECT_FALSE(r.result.bias_corrected);
    const allanins::DeviationWithConfidence& one = r;
    const allanins::NoiseCoefficients a = allanins::fit_noise(one), b = allanins::fit_noise(r.result, r.confidence);
    EXPECT_EQ(a.value, b.value);
    EXPECT_EQ(allanins::read_slopes(one).value, allanins::read_slopes(r.result, r.confidence).value);

    const auto plain = allanins::deviation_with_confidence(Statistic::oadev, y, 99.0, DataType::increment);
    const auto again = allanins::with_confidence(plain, y, 0.9);
    const auto direct = allanins::deviation_with_confidence(Statistic::oadev, y, 99.0, DataType::increment,
                                                            allanins::TauSpec::octave(), 0.9);
    EXPECT_EQ(again.confidence.edf, direct.confidence.edf);
    EXPECT_EQ(again.confidence.dev_lo, direct.confidence.dev_lo);
    EXPECT_EQ(again.result.dev, direct.result.dev);
    allanins::DeviationWithConfidence bare;
    bare.result = plain.result;
    EXPECT_THROW_NAMING([&] { allanins::fit_noise(bare); }, "carries no intervals");
}
