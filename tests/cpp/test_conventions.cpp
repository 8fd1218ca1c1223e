// Pins docs/conventions.md: frames, Euler angles, quaternion order, gravity and specific force, the
// state order and the signs with which each sensor error enters.
#include <gtest/gtest.h>

#include <cmath>

#include <Eigen/Geometry>

#include "allanins/error_model.hpp"

namespace {

using namespace allanins;

template <typename T>
class ConventionsTest : public ::testing::Test {};
using Scalars = ::testing::Types<float, double>;
TYPED_TEST_SUITE(ConventionsTest, Scalars);

template <typename T>
double tol() {
    return std::is_same_v<T, float> ? 1e-5 : 1e-12;
}

template <typename T>
PropagationOptions<T> grid(double t_end) {
    PropagationOptions<T> o;
    o.t_end = T(t_end);
    o.dt = T(0.01);
    return o;
}

TYPED_TEST(ConventionsTest, GeographicFrameIsRightHandedWithYUp) {
    using T = TypeParam;
    using V = Eigen::Matrix<T, 3, 1>;
    EXPECT_EQ(V::UnitX().cross(V::UnitY()), V::UnitZ());  // x north, y up -> z east
    const LevelFlightTrajectory<T> lf(T(100), T(0));
    EXPECT_EQ(lf.gravity_g(), V(T(0), -T(standard_gravity), T(0)));
    // at rest / level: the accelerometers read +g up
    EXPECT_NEAR(double(lf.sample(T(0)).f_b(1)), standard_gravity, tol<T>() * 10);
}

TYPED_TEST(ConventionsTest, EulerAngles) {
    using T = TypeParam;
    using V = Eigen::Matrix<T, 3, 1>;
    const T a = T(0.3);
    // positive yaw: nose to the left (towards -z)
    const V fwd = C_gb_from_euler(a, T(0), T(0)) * V::UnitX();
    EXPECT_NEAR(double(fwd(2)), -std::sin(0.3), tol<T>());
    EXPECT_NEAR(double(fwd(0)), std::cos(0.3), tol<T>());
    // positive pitch: nose up
    EXPECT_NEAR(double((C_gb_from_euler(T(0), a, T(0)) * V::UnitX())(1)), std::sin(0.3), tol<T>());
    // positive roll: starboard wing (body z) down
    EXPECT_NEAR(double((C_gb_from_euler(T(0), T(0), a) * V::UnitZ())(1)), -std::sin(0.3), tol<T>());
    // composition order yaw * pitch * roll
    const auto C = C_gb_from_euler(T(0.1), T(0.2), T(0.3));
    EXPECT_LT(double((C - rotation_y(T(0.1)) * rotation_z(T(0.2)) * rotation_x(T(0.3))).norm()), tol<T>());
    // right-handed elementary rotation: R_y maps z towards x
    EXPECT_NEAR(double((rotation_y(a) * V::UnitZ())(0)), std::sin(0.3), tol<T>());
    EXPECT_NEAR(double((rotation_z(a) * V::UnitX())(1)), std::sin(0.3), tol<T>());
    EXPECT_NEAR(double((rotation_x(a) * V::UnitY())(2)), std::sin(0.3), tol<T>());
}

TYPED_TEST(ConventionsTest, QuaternionOrderIsWxyz) {
    using T = TypeParam;
    using RM = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
    Eigen::Matrix<T, Eigen::Dynamic, 1> t(2);
    t << T(0), T(1);
    RM q(2, 4), f = RM::Zero(2, 3), w = RM::Zero(2, 3);
    const T a = T(0.4);
    q.row(0) << std::cos(a / 2), T(0), std::sin(a / 2), T(0);  // rotation a about y
    q.row(1) = q.row(0);
    const auto tr = SampledTrajectory<T>::from_quaternions(t, q, f, w);
    EXPECT_LT(double((tr.sample(T(0.5)).C_gb - rotation_y(a)).norm()), tol<T>() * 10);
}

TYPED_TEST(ConventionsTest, CoordinatedLeftTurnBanksLeft) {
    using T = TypeParam;
    const CoordinatedTurnTrajectory<T> turn(T(200), T(0.05));
    EXPECT_LT(turn.bank(), T(0));
    // the body up axis leans towards -z (the inside of a left turn at heading 0)
    EXPECT_LT(turn.sample(T(0)).C_gb(2, 1), T(0));
}

TYPED_TEST(ConventionsTest, StateOrderAndErrorSigns) {
    using T = TypeParam;
    const LevelFlightTrajectory<T> lf(T(100), T(0));
    const double t = 10, g = standard_gravity, b = 1e-3;
    {  // positive accelerometer x bias: dV_x = -b t, dS_x = -b t^2/2
        SensorErrors<T> s;
        s.accel_bias(0) = T(b);
        const auto x = propagate_envelope(lf, s, grid<T>(t)).at(T(t));
        EXPECT_NEAR(double(x(velocity_block + 0)), -b * t, 1e-4 * b * t);
        EXPECT_NEAR(double(x(position_block + 0)), -b * t * t / 2, 1e-4 * b * t * t);
    }
    {  // positive gyro z bias: dalpha_z = +w t, and dV_x < 0 like a positive accelerometer x bias
        SensorErrors<T> s;
        s.gyro_bias(2) = T(b);
        const auto x = propagate_envelope(lf, s, grid<T>(t)).at(T(t));
        EXPECT_NEAR(double(x(attitude_block + 2)), b * t, 1e-4 * b * t);
        EXPECT_NEAR(double(x(velocity_block + 0)), -g * b * t * t / 2, 1e-4 * g * b * t * t);
    }
    {  // positive gyro x bias: dV_z = +g w t^2/2 (dalpha_x x f_y)
        SensorErrors<T> s;
        s.gyro_bias(0) = T(b);
        const auto x = propagate_envelope(lf, s, grid<T>(t)).at(T(t));
        EXPECT_NEAR(double(x(velocity_block + 2)), g * b * t * t / 2, 1e-4 * g * b * t * t);
    }
    {  // body-axis errors are rotated by C_gb: a forward accelerometer bias at yaw 90 deg acts along -z
        const LevelFlightTrajectory<T> west(T(100), T(M_PI / 2));
        SensorErrors<T> s;
        s.accel_bias(0) = T(b);
        const auto x = propagate_envelope(west, s, grid<T>(t)).at(T(t));
        EXPECT_NEAR(double(x(velocity_block + 2)), b * t, 1e-4 * b * t);  // -C_gb (b,0,0) = (0,0,+b) t
        EXPECT_NEAR(double(x(velocity_block + 0)), 0.0, 1e-4 * b * t);
    }
}

TYPED_TEST(ConventionsTest, ScaleFactorInput) {
    // default: the whole specific force (g on the vertical axis); paper: the kinematic acceleration only
    using T = TypeParam;
    const PaperTrajectory<T> p;
    SensorErrors<T> s;
    s.accel_scale_factor(1, 1) = T(1e-3);
    const double t = 10;
    const auto phys = propagate_envelope(p, s, grid<T>(t)).at(T(t));
    EXPECT_NEAR(double(phys(1)), -1e-3 * (0.1 + standard_gravity) * t, 1e-4 * 1e-2 * t);
    s.accel_scale_factor_input = ScaleFactorInput::kinematic_acceleration;
    const auto kin = propagate_envelope(p, s, grid<T>(t)).at(T(t));
    EXPECT_NEAR(double(kin(1)), -1e-3 * 0.1 * t, 1e-4 * 1e-4 * t);
    EXPECT_EQ(paper_sensor_errors<T>().accel_scale_factor_input, ScaleFactorInput::kinematic_acceleration);
}

TYPED_TEST(ConventionsTest, QuantizationIsANonAccumulatingOffset) {
    using T = TypeParam;
    const LevelFlightTrajectory<T> lf(T(100), T(0));
    SensorErrors<T> s;
    s.gyro_quantization(1) = T(2e-6);
    s.accel_quantization(0) = T(1e-3);
    const auto env = propagate_envelope(lf, s, grid<T>(10));
    const auto cov = propagate_covariance(lf, s, grid<T>(10));
    for (T t : {T(1), T(10)}) {
        EXPECT_NEAR(double(env.at(t)(7)), 2e-6, 1e-11);
        EXPECT_NEAR(double(env.at(t)(0)), -1e-3, 1e-8);
        EXPECT_EQ(env.at(t)(3), T(0));
        EXPECT_NEAR(double(cov.at(t)(7)), 2e-6, 1e-11);
        EXPECT_NEAR(double(cov.at(t)(0)), 1e-3, 1e-8);
    }
}

TEST(ConventionsUnits, EngineeringUnitConversions) {
    EXPECT_NEAR(deg_per_sqrt_h, M_PI / 180 / 60, 1e-18);
    EXPECT_NEAR(m_per_s_per_sqrt_h, 1.0 / 60, 1e-18);
    EXPECT_NEAR(deg_per_h, M_PI / 180 / 3600, 1e-20);
    EXPECT_NEAR(arcmin, M_PI / 180 / 60, 1e-18);
    const auto s = paper_sensor_errors<double>();
    EXPECT_NEAR(s.gyro_arw(0), 0.021115 * M_PI / 180 / 60, 1e-15);
    EXPECT_NEAR(s.accel_vrw(2), 1.3086 / 60, 1e-15);
    EXPECT_NEAR(s.gyro_bias_instability(2), 4.0154e-2 * M_PI / 180 / 3600, 1e-18);
    EXPECT_EQ(s.accel_bias_instability(1), 3.4428e-3);
    EXPECT_EQ(std::string(error_source_name(ErrorSource::gyro_arw)), "gyro_arw");
    EXPECT_EQ(std::string(error_source_name(ErrorSource::accel_bias_instability)), "accel_bias_instability");
}

}  // namespace
