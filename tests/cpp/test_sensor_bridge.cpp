// From a noise fit to sensor errors (sensor_errors_from_fit.hpp): a fit of exact curves whose
// coefficients are known gives them back in the sensor-error fields; the rule for unresolved terms;
// channel maps; the checks. And the magnitude limit of SensorErrors::validate(): the largest value it
// accepts propagates without overflow, a larger one is refused by name.
#include <gtest/gtest.h>

#include <allanins/navigation.hpp>
#include <allanins/propagation.hpp>
#include <allanins/sensor_errors_from_fit.hpp>

#include <cmath>
#include <limits>
#include <vector>

#include "expect_throw.hpp"
#include "model_curve.hpp"

namespace {

using allanins::FitToSensorOptions;
using allanins::NoiseCoefficients;
using allanins::SensorErrorsd;
using allanins::UnresolvedTerms;
using allanins_test::Coef;

// Six exact curves in the order of an IMU file (ax ay az gx gy gz), SI: accelerometers with white
// noise, flicker and a rate random walk; gyros with quantization, white noise, flicker and a random
// walk. No curve has a rate ramp, the accelerometers no quantization: those terms cannot be resolved.
std::vector<Coef> six_channels() {
    std::vector<Coef> q(6);
    for (int i = 0; i < 3; ++i) {
        q[static_cast<std::size_t>(i)] << 0.0, 1e-3 * (1 + i), 2e-4 * (1 + i), 1e-5 * (2 + i), 0.0;      // m/s, m/s/sqrt(s), ...
        q[static_cast<std::size_t>(3 + i)] << 2e-6 * (1 + i), 5e-5 * (1 + i), 1e-5 * (3 - i), 4e-7 * (1 + i), 0.0;  // rad, rad/sqrt(s), ...
    }
    return q;
}

class SensorBridge : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        auto [r, ci] = allanins_test::model_curve(six_channels(), 1440001, 100.0);
        fit_ = new NoiseCoefficients(allanins::fit_noise(r, ci));
        tau_lo_ = r.taus[0];
        tau_hi_ = r.taus[r.taus.size() - 1];
    }
    static void TearDownTestSuite() {
        delete fit_;
        fit_ = nullptr;
    }
    static NoiseCoefficients* fit_;
    static double tau_lo_, tau_hi_;
};
NoiseCoefficients* SensorBridge::fit_ = nullptr;
double SensorBridge::tau_lo_ = 0.0, SensorBridge::tau_hi_ = 0.0;

// The fields are the generating coefficients (not the fit's own numbers): N and K as given, B the
// floor of the exact curve / 0.6643, Q of the gyros as given; the ramp is never a trend.
TEST_F(SensorBridge, AFitOfExactCurvesGivesTheirCoefficientsBack) {
    const auto q = six_channels();
    const NoiseCoefficients& f = *fit_;
    const SensorErrorsd s = allanins::sensor_errors_from_fit(f);
    for (int i = 0; i < 3; ++i) {
        const Coef& a = q[static_cast<std::size_t>(i)];
        const Coef& g = q[static_cast<std::size_t>(3 + i)];
        ASSERT_TRUE(f.resolved(i, 1) && f.resolved(i, 3) && f.resolved(3 + i, 0) && f.resolved(3 + i, 1) && f.resolved(3 + i, 3))
            << "axis " << i;
        EXPECT_NEAR(s.accel_vrw(i), a[1], 1e-6 * a[1]) << "axis " << i;
        EXPECT_NEAR(s.accel_rrw(i), a[3], 1e-6 * a[3]) << "axis " << i;
        EXPECT_NEAR(s.gyro_quantization(i), g[0], 1e-6 * g[0]) << "axis " << i;
        EXPECT_NEAR(s.gyro_arw(i), g[1], 1e-6 * g[1]) << "axis " << i;
        EXPECT_NEAR(s.gyro_rrw(i), g[3], 1e-6 * g[3]) << "axis " << i;
        const double ba = allanins_test::exact_floor_b(a, tau_lo_, tau_hi_), bg = allanins_test::exact_floor_b(g, tau_lo_, tau_hi_);
        EXPECT_NEAR(s.accel_bias_instability(i), ba, 1e-6 * ba) << "axis " << i;
        EXPECT_NEAR(s.gyro_bias_instability(i), bg, 1e-6 * bg) << "axis " << i;
    }
    // what a noise fit does not contain stays zero: ramps (sign unknown), biases, scale factors
    EXPECT_TRUE(s.accel_trend.isZero(0.0) && s.gyro_trend.isZero(0.0));
    EXPECT_TRUE(s.accel_bias.isZero(0.0) && s.gyro_bias.isZero(0.0));
    EXPECT_TRUE(s.accel_scale_factor.isZero(0.0) && s.gyro_misalignment.isZero(0.0));
}

// The accelerometers have no quantization: the fit cannot resolve it and reports a bound. "bound"
// keeps the bound (the fit's value, positive and below the curve), "zero" gives exactly 0, and the
// resolved terms are the same under both rules.
TEST_F(SensorBridge, UnresolvedTermsAtTheirBoundOrZero) {
    const NoiseCoefficients& f = *fit_;
    FitToSensorOptions zero;
    zero.unresolved = UnresolvedTerms::zero;
    const SensorErrorsd b = allanins::sensor_errors_from_fit(f), z = allanins::sensor_errors_from_fit(f, zero);
    for (int i = 0; i < 3; ++i) {
        ASSERT_FALSE(f.resolved(i, 0)) << "axis " << i;
        EXPECT_EQ(b.accel_quantization(i), f.value(i, 0));
        EXPECT_GT(b.accel_quantization(i), 0.0);
        // a term alone lies below the curve: Q^2 3 / tau0^2 <= sigma^2(tau0), with the 95 % margin
        const double dev0 = allanins_test::exact_dev(six_channels()[static_cast<std::size_t>(i)], tau_lo_);
        EXPECT_LT(b.accel_quantization(i) * std::sqrt(3.0) / tau_lo_, 1.1 * dev0);
        EXPECT_EQ(z.accel_quantization(i), 0.0);
        EXPECT_EQ(z.accel_vrw(i), b.accel_vrw(i));
        EXPECT_EQ(z.gyro_quantization(i), b.gyro_quantization(i));
        EXPECT_EQ(z.gyro_arw(i), b.gyro_arw(i));
    }
    EXPECT_EQ(allanins::parse_unresolved_terms("zero"), UnresolvedTerms::zero);
    EXPECT_EQ(allanins::parse_unresolved_terms("bound"), UnresolvedTerms::bound);
    EXPECT_THROW_NAMING([] { allanins::parse_unresolved_terms("upper"); }, "'bound'", "'zero'", "upper");
}

// A hand-made table: every field is the entry of its channel and term, whatever the channel order;
// unmapped axes are zero.
TEST(SensorBridgeTable, ChannelMapsAndTheRuleCellByCell) {
    NoiseCoefficients c;
    const int C = 4;
    c.value.resize(C, 5);
    c.resolved.resize(C, 5);
    for (int ch = 0; ch < C; ++ch)
        for (int j = 0; j < 5; ++j) {
            c.value(ch, j) = (ch + 1) * 10.0 + j;      // 10 + j for channel 0, 20 + j for channel 1, ...
            c.resolved(ch, j) = (ch + j) % 2 == 0;     // a checkerboard of resolved terms
        }
    FitToSensorOptions o;
    o.gyro_channels = {2, -1, 0};  // gyro x in channel 2, no gyro y, gyro z in channel 0
    o.accel_channels = {-1, 3, -1};
    for (auto rule : {UnresolvedTerms::bound, UnresolvedTerms::zero}) {
        o.unresolved = rule;
        const SensorErrorsd s = allanins::sensor_errors_from_fit(c, o);
        auto want = [&](int ch, int j) {
            return rule == UnresolvedTerms::zero && (ch + j) % 2 != 0 ? 0.0 : (ch + 1) * 10.0 + j;
        };
        EXPECT_EQ(s.gyro_quantization(0), want(2, 0));
        EXPECT_EQ(s.gyro_arw(0), want(2, 1));
        EXPECT_EQ(s.gyro_bias_instability(0), want(2, 2));
        EXPECT_EQ(s.gyro_rrw(0), want(2, 3));
        EXPECT_EQ(s.gyro_arw(2), want(0, 1));
        EXPECT_EQ(s.gyro_bias_instability(2), want(0, 2));
        EXPECT_EQ(s.accel_vrw(1), want(3, 1));
        EXPECT_EQ(s.accel_rrw(1), want(3, 3));
        EXPECT_EQ(s.accel_quantization(1), want(3, 0));
        EXPECT_EQ(s.gyro_arw(1), 0.0);
        EXPECT_EQ(s.gyro_rrw(1), 0.0);
        EXPECT_EQ(s.accel_vrw(0), 0.0);
        EXPECT_EQ(s.accel_vrw(2), 0.0);
        EXPECT_TRUE(s.gyro_trend.isZero(0.0) && s.accel_trend.isZero(0.0));  // R (column 4) never enters
    }
}

TEST(SensorBridgeTable, BadInputIsRefusedByName) {
    NoiseCoefficients c;
    c.value = Eigen::MatrixXd::Constant(6, 5, 1e-3);
    c.resolved.setConstant(6, 5, true);
    using allanins::sensor_errors_from_fit;
    {
        NoiseCoefficients w = c;
        w.value.resize(6, 4);
        EXPECT_THROW_NAMING([&] { sensor_errors_from_fit(w); }, "5 columns", "got 4");
    }
    {
        NoiseCoefficients w = c;
        w.resolved.setConstant(5, 5, true);
        EXPECT_THROW_NAMING([&] { sensor_errors_from_fit(w); }, "resolved is 5 x 5");
    }
    {
        FitToSensorOptions o;
        o.gyro_channels = {3, 4, 6};
        EXPECT_THROW_NAMING([&] { sensor_errors_from_fit(c, o); }, "gyro z is channel 6", "0 .. 5");
        o.gyro_channels = {3, 4, 1};
        EXPECT_THROW_NAMING([&] { sensor_errors_from_fit(c, o); }, "channel 1", "accel y", "gyro z");
        o.gyro_channels = {-1, -1, -1};
        o.accel_channels = {-1, -1, -1};
        EXPECT_THROW_NAMING([&] { sensor_errors_from_fit(c, o); }, "no sensor axis");
        o.accel_channels = {-2, 0, 1};
        EXPECT_THROW_NAMING([&] { sensor_errors_from_fit(c, o); }, "accel x is channel -2");
    }
    {
        NoiseCoefficients w = c;
        w.value(4, 1) = std::numeric_limits<double>::quiet_NaN();
        EXPECT_THROW_NAMING([&] { sensor_errors_from_fit(w); }, "gyro y (channel 4) term N", "finite");
        w.value(4, 1) = -1e-3;
        EXPECT_THROW_NAMING([&] { sensor_errors_from_fit(w); }, "gyro y (channel 4) term N", ">= 0");
        // an unmapped channel is not read
        FitToSensorOptions o;
        o.gyro_channels = {3, -1, 5};
        EXPECT_EQ(sensor_errors_from_fit(w, o).gyro_arw(1), 0.0);
    }
    {
        NoiseCoefficients w = c;
        w.value(0, 3) = 1e200;  // finite, but beyond any sensor: refused by the sensor-error check
        EXPECT_THROW_NAMING([&] { sensor_errors_from_fit(w); }, "accel_rrw", "beyond any sensor");
    }
}

// The limit is the fourth root of the largest double (2^256 up to rounding), and 2^32 for float.
TEST(SensorErrorLimit, IsTheFourthRootOfTheRange) {
    EXPECT_NEAR(allanins::sensor_error_limit<double>(), std::ldexp(1.0, 256), 1e-15 * std::ldexp(1.0, 256));
    EXPECT_NEAR(double(allanins::sensor_error_limit<float>()), std::ldexp(1.0, 32), 1e-6 * std::ldexp(1.0, 32));
}

bool all_finite(const allanins::Propagation<double>& p) { return p.x.allFinite() && p.P_end.allFinite(); }

// At the limit, the article's 600 s and an hour on the local-level model stay finite in both modes (an
// ARW is the source that the model squares and integrates the most often); the white-noise response is
// linear in n, so the envelope at the limit is the limit times the response of a unit ARW. Beyond the
// limit (and at the fuzzer's 1.8e308, which gave NaN before) the sensor errors are refused by name.
TEST(SensorErrorLimit, TheLargestAcceptedValuePropagatesAndALargerOneIsRefused) {
    const double L = allanins::sensor_error_limit<double>();
    allanins::PaperTrajectoryd paper;
    allanins::PropagationOptions<double> o;
    o.t_end = 600.0;
    o.dt = 0.01;
    for (const char* field : {"gyro_arw", "accel_vrw", "gyro_rrw", "gyro_bias", "gyro_scale_factor"}) {
        SensorErrorsd s, unit;
        const std::string f = field;
        if (f == "gyro_arw") s.gyro_arw.setConstant(L), unit.gyro_arw.setConstant(1.0);
        if (f == "accel_vrw") s.accel_vrw.setConstant(L), unit.accel_vrw.setConstant(1.0);
        if (f == "gyro_rrw") s.gyro_rrw.setConstant(L), unit.gyro_rrw.setConstant(1.0);
        if (f == "gyro_bias") s.gyro_bias.setConstant(L), unit.gyro_bias.setConstant(1.0);
        if (f == "gyro_scale_factor") s.gyro_scale_factor.setConstant(L), unit.gyro_scale_factor.setConstant(1.0);
        const auto env = allanins::propagate_envelope(paper, s, o), cov = allanins::propagate_covariance(paper, s, o);
        EXPECT_TRUE(all_finite(env)) << field;
        EXPECT_TRUE(all_finite(cov)) << field;
        const auto env1 = allanins::propagate_envelope(paper, unit, o);
        for (int k = 0; k < 9; ++k) {
            const double want = L * env1.x(env1.x.rows() - 1, k);
            EXPECT_NEAR(env.x(env.x.rows() - 1, k), want, 1e-12 * std::abs(want) + 1e-300) << field << " state " << k;
        }
        if (f == "gyro_arw") s.gyro_arw(1) = 2.0 * L;
        if (f == "accel_vrw") s.accel_vrw(1) = 2.0 * L;
        if (f == "gyro_rrw") s.gyro_rrw(1) = 2.0 * L;
        if (f == "gyro_bias") s.gyro_bias(1) = -2.0 * L;
        if (f == "gyro_scale_factor") s.gyro_scale_factor(1, 2) = -2.0 * L;
        EXPECT_THROW_NAMING([&] { allanins::propagate_envelope(paper, s, o); }, field, "beyond any sensor");
    }
    SensorErrorsd fuzz;
    fuzz.gyro_arw.setConstant(1.79769313e308);
    EXPECT_THROW_NAMING([&] { allanins::propagate_covariance(paper, fuzz, o); }, "gyro_arw", "beyond any sensor");

    // an hour at 55 N on the local-level model, vertical channel held
    const auto traj = allanins::NavigationTrajectory<double>::stationary(3600.0, 55.0, 0.0, 0.0);
    allanins::PropagationOptions<double> ll;
    ll.t_end = 3600.0;
    ll.dt = 1.0;
    ll.model.model = allanins::ErrorModel::local_level;
    ll.model.vertical = allanins::VerticalChannel::held;
    SensorErrorsd s;
    s.gyro_arw.setConstant(L);
    s.accel_rrw.setConstant(L);
    EXPECT_TRUE(all_finite(allanins::propagate_covariance(traj, s, ll)));
    EXPECT_TRUE(all_finite(allanins::propagate_envelope(traj, s, ll)));
}

}  // namespace
