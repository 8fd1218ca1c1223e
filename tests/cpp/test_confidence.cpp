// Confidence intervals: chi-squared quantiles against scipy, EDF and intervals against Stable32's output
// for PHASE.DAT (the NBS 1000-point set, regenerated here), noise identification on synthetic power-law
// noise, and the coverage of the intervals over many seeds.
#include <gtest/gtest.h>

#include <allanins/confidence.hpp>
#include <allanins/detail/chi2.hpp>  // the chi-squared quantile, checked directly

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "nbs_data.hpp"

namespace {

using allanins_test::nbs1000;

using allanins::DataType;
using allanins::Statistic;
using allanins::TauSpec;


struct Quantile {
    double nu, p, x;
};
// Reference values computed with scipy.stats.chi2.ppf(p, nu) (scipy 1.x), 17 significant digits.
const Quantile kScipy[] = {
    {0.5, 0.0005, 8.4371223663899493e-14}, {0.5, 0.1585, 0.00085227439437953866}, {0.5, 0.8415, 0.96532158649182609},
    {0.5, 0.9995, 9.9715373214094196},     {1, 0.0005, 3.9269913310292265e-07},   {1, 0.1585, 0.039990068795612933},
    {1, 0.8415, 1.9884790397914105},       {1, 0.9995, 12.115665146397379},       {2.5, 0.0005, 0.0050591674226651579},
    {2.5, 0.1585, 0.57374575462138877},    {2.5, 0.8415, 4.4513712933540788},     {2.5, 0.9995, 16.508919508696007},
    {10, 0.0005, 1.2649820806643883},      {10, 0.1585, 5.6786568854839095},      {10, 0.8415, 14.32916131025781},
    {10, 0.9995, 31.41981250740049},       {100, 0.0005, 59.895657986564274},     {100, 0.1585, 85.897124858589649},
    {100, 0.8415, 114.10518061257372},     {100, 0.9995, 153.16695508166811},     {1000, 0.0005, 859.36150558063025},
    {1000, 0.1585, 955.26573686677466},    {1000, 0.8415, 1044.7360343449384},    {1000, 0.9995, 1153.7378500648349},
    {1e5, 0.0005, 98534.980270548142},     {1e5, 0.1585, 99552.501717643579},     {1e5, 0.8415, 100447.49999503999},
    {1e5, 0.9995, 101478.12311037046},     {1e6, 0.0005, 995353.0431881859},      {1e6, 0.1585, 998584.88008236839},
    {1e6, 0.8415, 1001415.1216297834},     {1e6, 0.9995, 1004660.0602293109},
};

TEST(ChiSquared, QuantilesMatchScipy) {
    for (const auto& q : kScipy) {
        const double x = allanins::detail::chi2_quantile(q.p, q.nu);
        EXPECT_NEAR(x, q.x, 1e-10 * q.x) << "nu " << q.nu << " p " << q.p;
        EXPECT_NEAR(allanins::detail::chi2_cdf(x, q.nu), q.p, 1e-9) << "nu " << q.nu << " p " << q.p;
    }
}

TEST(ChiSquared, IntervalRejectsBadArguments) {
    double lo, hi;
    EXPECT_THROW(allanins::chi2_interval(1.0, 10.0, 1.0, lo, hi), allanins::invalid_argument);
    EXPECT_THROW(allanins::chi2_interval(1.0, 10.0, 0.0, lo, hi), allanins::invalid_argument);
    EXPECT_THROW(allanins::chi2_interval(1.0, 0.0, 0.683, lo, hi), allanins::invalid_argument);
    allanins::chi2_interval(2.0, 50.0, 0.9, lo, hi);
    EXPECT_LT(lo, 2.0);
    EXPECT_GT(hi, 2.0);
}

struct Stable32Row {
    Statistic stat;
    std::int64_t m;
    double lo, sigma, hi;  // Stable32 1.60 Min Sigma, Sigma, Max Sigma (5 digits), alpha = 0 at every row
};
// Stable32 1.60 output for PHASE.DAT (octave grid, confidence factor 0.683), as published in its result
// files; PHASE.DAT is the NBS 1000-point set as phase.
const Stable32Row kPhaseDat[] = {
    {Statistic::adev, 1, 2.8515e-01, 2.9223e-01, 2.9987e-01},   {Statistic::adev, 16, 5.6510e-02, 6.2381e-02, 7.0567e-02},
    {Statistic::adev, 128, 2.6481e-02, 3.3855e-02, 5.5744e-02}, {Statistic::oadev, 1, 2.8515e-01, 2.9223e-01, 2.9987e-01},
    {Statistic::oadev, 16, 5.7696e-02, 6.1915e-02, 6.7217e-02}, {Statistic::oadev, 128, 2.3045e-02, 2.7674e-02, 3.7027e-02},
    {Statistic::mdev, 1, 2.8515e-01, 2.9223e-01, 2.9987e-01},   {Statistic::mdev, 16, 3.8022e-02, 4.1376e-02, 4.5809e-02},
    {Statistic::mdev, 128, 1.4874e-02, 1.8669e-02, 2.8584e-02}, {Statistic::tdev, 1, 1.6463e-01, 1.6872e-01, 1.7313e-01},
    {Statistic::tdev, 16, 3.5123e-01, 3.8221e-01, 4.2317e-01},  {Statistic::tdev, 128, 1.0992e+00, 1.3797e+00, 2.1124e+00},
    {Statistic::hdev, 1, 2.8635e-01, 2.9439e-01, 3.0315e-01},   {Statistic::hdev, 16, 5.3296e-02, 5.9589e-02, 6.8811e-02},
    {Statistic::hdev, 128, 2.8841e-02, 3.8060e-02, 7.3807e-02}, {Statistic::ohdev, 1, 2.8635e-01, 2.9439e-01, 3.0315e-01},
    {Statistic::ohdev, 16, 5.6173e-02, 6.0638e-02, 6.6369e-02}, {Statistic::ohdev, 128, 2.3761e-02, 2.9147e-02, 4.1367e-02},
};

TEST(Stable32, PhaseDatIntervalsAndNoiseId) {
    const Eigen::VectorXd y = nbs1000();
    for (const auto& row : kPhaseDat) {
        const auto r = allanins::deviation(row.stat, y, 1.0, DataType::rate, TauSpec::list({static_cast<double>(row.m)}));
        ASSERT_NEAR(r.dev(0, 0), row.sigma, 0.5e-4 * row.sigma);
        const auto ci = allanins::confidence(r, y, DataType::rate);
        EXPECT_EQ(ci.alpha(0, 0), 0) << allanins::name(row.stat) << " m " << row.m;
        // the published bounds have 5 digits; the sigma they were computed from, too
        EXPECT_NEAR(ci.dev_lo(0, 0), row.lo, 6e-4 * row.lo) << allanins::name(row.stat) << " m " << row.m;
        EXPECT_NEAR(ci.dev_hi(0, 0), row.hi, 6e-4 * row.hi) << allanins::name(row.stat) << " m " << row.m;
    }
}

TEST(Edf, ClosedFormsAndLimits) {
    // The asymptotic tables of Greenhall and Riley take over from the exact sum at J > 100, i.e. from
    // m = 34 for oadev (J = 3m): the two must join smoothly (edf ~ r = M / m for every alpha).
    for (Statistic s : {Statistic::oadev, Statistic::mdev})
        for (int a = -2; a <= 2; ++a) {
            const double e33 = allanins::edf(s, a, 33, 1000001) * 33.0, e34 = allanins::edf(s, a, 34, 1000001) * 34.0;
            EXPECT_NEAR(e34 / e33, 1.0, 0.035) << allanins::name(s) << " alpha " << a;
        }
    // white FM, oadev, long record: Table 2 gives 1/edf = (2/3 - 1/(3r)) / r
    const double r = (1.0 + (1000001.0 - (1.0 + 2.0 * 1000.0))) / 1000.0;  // M / S, L = m / F + m d
    EXPECT_NEAR(allanins::edf(Statistic::oadev, 0, 1000, 1000001), r / (2.0 / 3.0 - 1.0 / (3.0 * r)), 1e-6 * r);
    // every statistic, every admitted alpha: positive, finite, decreasing in m
    for (Statistic s : {Statistic::adev, Statistic::oadev, Statistic::mdev, Statistic::tdev, Statistic::hdev,
                        Statistic::ohdev})
        for (int a = allanins::min_alpha(s); a <= 2; ++a) {
            double prev = 1e300;
            for (std::int64_t m : {1, 2, 4, 8, 16, 32, 64, 128, 256, 1024, 4096, 16384}) {
                if (allanins::number_of_terms(s, 100000, m) < 1) continue;
                const double v = allanins::edf(s, a, m, 100000);
                EXPECT_TRUE(std::isfinite(v) && v > 0.0) << allanins::name(s) << " alpha " << a << " m " << m;
                EXPECT_LE(v, prev * 1.0001) << allanins::name(s) << " alpha " << a << " m " << m;
                prev = v;
            }
        }
    EXPECT_THROW(allanins::edf(Statistic::oadev, -3, 1, 1000), allanins::invalid_argument);
    EXPECT_THROW(allanins::edf(Statistic::oadev, 0, 600, 1000), allanins::invalid_argument);
    EXPECT_NO_THROW(allanins::edf(Statistic::ohdev, -4, 4, 1000));
}

// ---- power-law noise for the identification tests ----
template <typename Scalar>
Eigen::Matrix<Scalar, Eigen::Dynamic, 1> power_law_rate(int alpha, Eigen::Index n, std::uint64_t seed) {
    std::mt19937_64 gen(seed);
    std::normal_distribution<double> g(0.0, 1.0);
    Eigen::VectorXd w(n + 1);
    for (auto& v : w) v = g(gen);
    Eigen::Matrix<Scalar, Eigen::Dynamic, 1> y(n);
    double acc = 0.0;
    for (Eigen::Index i = 0; i < n; ++i) {
        switch (alpha) {
            case 2: y[i] = static_cast<Scalar>(w[i + 1] - w[i]); break;  // white phase
            case 0: y[i] = static_cast<Scalar>(w[i]); break;             // white frequency
            case -2: acc += w[i]; y[i] = static_cast<Scalar>(acc); break;  // random-walk frequency
            default: break;
        }
    }
    return y;
}

template <typename Scalar>
class NoiseId : public ::testing::Test {};
using Scalars = ::testing::Types<float, double>;
TYPED_TEST_SUITE(NoiseId, Scalars);

TYPED_TEST(NoiseId, IdentifiesPowerLaws) {
    for (int alpha : {2, 0, -2}) {
        const auto y = power_law_rate<TypeParam>(alpha, 1 << 15, 7 + alpha);
        for (Statistic s : {Statistic::oadev, Statistic::adev, Statistic::mdev, Statistic::ohdev}) {
            const auto r = allanins::deviation(s, y, 1.0, DataType::rate, TauSpec::octave());
            const auto ci = allanins::confidence(r, y, DataType::rate);
            for (Eigen::Index k = 0; k < r.dev.rows(); ++k) {
                // the ACF method needs a few hundred points to be reliable (with 32 to 64 points it misses
                // one white-FM record in 4 to 10, in allantools' implementation too)
                if (r.m[static_cast<std::size_t>(k)] > 128) break;
                EXPECT_EQ(ci.alpha(k, 0), alpha) << allanins::name(s) << " m " << r.m[static_cast<std::size_t>(k)];
                EXPECT_LT(ci.dev_lo(k, 0), r.dev(k, 0));
                EXPECT_GT(ci.dev_hi(k, 0), r.dev(k, 0));
            }
        }
    }
}

TEST(NoiseIdB1, ShortRecordsFallBackToB1) {
    // 20 averages: below the 30 points of the ACF method
    const auto y = power_law_rate<double>(0, 2000, 3);
    int hits = 0, total = 0;
    for (std::uint64_t seed = 0; seed < 40; ++seed) {
        const auto ys = power_law_rate<double>(seed % 2 ? 0 : -2, 2000, 100 + seed);
        const auto r = allanins::oadev(ys, 1.0, DataType::rate, TauSpec::list({100.0}));
        const auto ci = allanins::confidence(r, ys, DataType::rate);
        hits += ci.alpha(0, 0) == (seed % 2 ? 0 : -2);
        ++total;
    }
    EXPECT_GE(hits, total * 3 / 4) << hits << " of " << total;
    (void)y;
}

// A record longer than kRnExactPoints: the R(n) ratio's modified Allan variance comes from every b-th
// window and running sums of the phase (rn_prefix). Checked against the statistic itself (every window)
// at the large m where B1 asks for R(n): the estimate follows it and the decision is the same.
TEST(NoiseIdRn, LongRecordsEstimateTheModifiedVarianceFromFewerWindows) {
    namespace d = allanins::detail;
    const Eigen::Index n = 300'000;
    ASSERT_GT(n, d::kRnExactPoints);
    for (int alpha : {2, 0, -2}) {
        const auto y = power_law_rate<double>(alpha, n, 40 + alpha);
        d::PhaseRecord u;
        d::to_phase(y, 0, DataType::rate, 1.0, u);
        const auto nx = static_cast<Eigen::Index>(u.size());
        const std::vector<double> prefix = d::rn_prefix(u.data(), nx);
        ASSERT_EQ(static_cast<Eigen::Index>(prefix.size()), nx / 64 + 1);
        long double run = 0.0L, abs_sum = 0.0L;
        for (Eigen::Index i = 0; i < nx; ++i) {
            if (i % 64 == 0) {
                ASSERT_NEAR(prefix[static_cast<std::size_t>(i / 64)], static_cast<double>(run),
                            1e-14 * static_cast<double>(abs_sum) + 1e-300) << "alpha " << alpha << " at " << i;
            }
            run += u[static_cast<std::size_t>(i)];
            abs_sum += std::fabs(u[static_cast<std::size_t>(i)]);
        }
        for (std::int64_t m : {nx / 30, nx / 12, nx / 5 + 7}) {
            const double md = static_cast<double>(m);
            const double exact = d::modified_allan_sum(u.data(), nx, m) /
                                 (2.0 * md * md * md * md * static_cast<double>(nx - 3 * m + 1));
            const double est = d::rn_modified_variance(u.data(), nx, m, prefix);
            EXPECT_NEAR(est / exact, 1.0, 0.05) << "alpha " << alpha << " m " << m;
            const double ovar = d::overlapping_allan_sum(u.data(), nx - 2 * m, m) /
                                (2.0 * md * md * static_cast<double>(nx - 2 * m));
            EXPECT_EQ(d::noise_id_rn(est, ovar, m), d::noise_id_rn(exact, ovar, m)) << "alpha " << alpha << " m " << m;
        }
    }
    // a short record is exact
    const auto y = power_law_rate<double>(2, 5000, 9);
    d::PhaseRecord u;
    d::to_phase(y, 0, DataType::rate, 1.0, u);
    const auto nx = static_cast<Eigen::Index>(u.size());
    EXPECT_TRUE(d::rn_prefix(u.data(), nx).empty());
    const double exact = d::modified_allan_sum(u.data(), nx, 300) / (2.0 * std::pow(300.0, 4) * static_cast<double>(nx - 900 + 1));
    EXPECT_EQ(d::rn_modified_variance(u.data(), nx, 300, {}), exact);
}

TEST(Coverage, WhiteFrequencyIntervalsCoverTheTruth) {
    // white FM of unit variance: oadev(tau) = 1 / sqrt(m) exactly; the 68.3 % interval must hold it in
    // about 68 % of records at every tau
    const std::vector<double> taus = {1, 4, 16, 64, 256};
    std::vector<int> covered(taus.size(), 0);
    const int runs = 300;
    for (int s = 0; s < runs; ++s) {
        const auto y = power_law_rate<double>(0, 4096, 1000 + s);
        const auto r = allanins::oadev(y, 1.0, DataType::rate, TauSpec::list(taus));
        const auto ci = allanins::confidence(r, y, DataType::rate);
        for (std::size_t k = 0; k < taus.size(); ++k) {
            const double truth = 1.0 / std::sqrt(taus[k]);
            covered[k] += ci.dev_lo(static_cast<Eigen::Index>(k), 0) <= truth && truth <= ci.dev_hi(static_cast<Eigen::Index>(k), 0);
        }
    }
    for (std::size_t k = 0; k < taus.size(); ++k) {
        const double f = static_cast<double>(covered[k]) / runs;
        EXPECT_GT(f, 0.60) << "tau " << taus[k];
        EXPECT_LT(f, 0.77) << "tau " << taus[k];
    }
}

TEST(Confidence, KnownAlphaAndShapeChecks) {
    const Eigen::VectorXd y = nbs1000();
    const auto r = allanins::oadev(y, 1.0);
    Eigen::MatrixXi a = Eigen::MatrixXi::Zero(1, 1);
    const auto ci = allanins::confidence(r, a, 0.95);
    EXPECT_EQ(ci.edf.rows(), r.dev.rows());
    EXPECT_DOUBLE_EQ(ci.confidence, 0.95);
    Eigen::MatrixXi bad = Eigen::MatrixXi::Zero(3, 2);
    EXPECT_THROW(allanins::confidence(r, bad), allanins::invalid_argument);
    Eigen::MatrixXi low = Eigen::MatrixXi::Constant(1, 1, -3);
    EXPECT_THROW(allanins::confidence(r, low), allanins::invalid_argument);
    const Eigen::VectorXd shorter = y.head(999);
    EXPECT_THROW(allanins::confidence(r, shorter, DataType::rate), allanins::invalid_argument);
    EXPECT_THROW(allanins::confidence(r, y, DataType::rate, 1.5), allanins::invalid_argument);
}

}  // namespace

TEST(DeviationWithConfidence, SameAsTheTwoCalls) {
    std::mt19937_64 gen(31);
    std::normal_distribution<double> g;
    Eigen::MatrixXd y(20'000, 2);
    double walk = 0.0;
    for (Eigen::Index i = 0; i < y.rows(); ++i) {
        walk += 0.05 * g(gen);
        y.row(i) << 9.8 + g(gen), walk + 0.1 * g(gen);
    }
    for (auto s : {allanins::Statistic::adev, allanins::Statistic::oadev, allanins::Statistic::mdev,
                   allanins::Statistic::tdev, allanins::Statistic::hdev, allanins::Statistic::ohdev})
        for (auto type : {allanins::DataType::rate, allanins::DataType::phase}) {
            const auto taus = allanins::TauSpec::per_decade(7);
            const auto r = allanins::deviation(s, y, 50.0, type, taus);
            const auto ci = allanins::confidence(r, y, type, 0.9);
            const auto both = allanins::deviation_with_confidence(s, y, 50.0, type, taus, 0.9);
            ASSERT_EQ(both.result.m, r.m);
            EXPECT_EQ(both.result.n, r.n);
            EXPECT_EQ(both.result.dev, r.dev);
            EXPECT_EQ(both.confidence.alpha, ci.alpha);
            EXPECT_EQ(both.confidence.edf, ci.edf);
            EXPECT_EQ(both.confidence.dev_lo, ci.dev_lo);
            EXPECT_EQ(both.confidence.dev_hi, ci.dev_hi);
            EXPECT_EQ(both.confidence.confidence, 0.9);
        }
    EXPECT_THROW(allanins::deviation_with_confidence(allanins::Statistic::oadev, y, 50.0, allanins::DataType::rate,
                                                     allanins::TauSpec::octave(), 1.0),
                 allanins::invalid_argument);
    EXPECT_THROW(allanins::deviation_with_confidence(allanins::Statistic::oadev, y, -1.0), allanins::invalid_argument);
}

// White phase noise (alpha = 2) on the overlapping Hadamard deviation with a short record (r = M / m
// <= d): the basic sum has M terms. At a given r the EDF is proportional to m, so a huge m must give
// m times what a small one gives, at once (it summed 5.6e10 terms before: tests/fuzz/fuzz_core.py).
TEST(Edf, WhitePhaseShortRecordScalesWithTheAveragingFactor) {
    using allanins::Statistic;
    for (const double r : {0.5, 1.25, 2.0, 3.0}) {
        const std::int64_t m0 = 20;
        const auto M0 = static_cast<std::int64_t>(r * m0);
        const double per_m = allanins::edf(Statistic::ohdev, 2, m0, M0 + 3 * m0) / static_cast<double>(m0);
        for (const std::int64_t m : {std::int64_t(1000), std::int64_t(1) << 36}) {
            const auto M = static_cast<std::int64_t>(r * static_cast<double>(m));
            const double v = allanins::edf(Statistic::ohdev, 2, m, M + 3 * m);
            EXPECT_NEAR(v / static_cast<double>(m), per_m, 1e-9 * per_m) << "r = " << r << ", m = " << m;
        }
    }
    // the fuzzer's input (m = 9.5e10, r = 0.59): finite, and twice as large for twice m at the same r
    const std::int64_t mf = 94506057373, Mf = 339302416416 - 3 * mf;
    const double vf = allanins::edf(Statistic::ohdev, 2, mf, Mf + 3 * mf);
    EXPECT_TRUE(std::isfinite(vf) && vf > 0.0) << vf;
    EXPECT_NEAR(allanins::edf(Statistic::ohdev, 2, 2 * mf, 2 * Mf + 6 * mf), 2.0 * vf, 1e-9 * vf);
}
