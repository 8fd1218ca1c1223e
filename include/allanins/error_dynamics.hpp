#pragma once
/// @file
/// @brief The one definition of the SINS error dynamics. For a trajectory sample and the model options
/// it gives the state-space form of the linear error model
///
///     x' = F x + G e,        e = (e_a, e_g)
///
/// with x the error states, e_a (m/s^2) and e_g (rad/s) the accelerometer and gyro errors in the model's
/// own body axes and sign, and the sensor-error input e(t) of given sensor errors. SensorErrors are
/// always in the sensor axes forward-right-down with the physical sign (sensor_errors.hpp): the
/// local-level model takes them as they are; the article model's body axes are x forward, y up, z
/// starboard and it subtracts e_a, so its entry points convert them once (article_frame) and the
/// functions below, which work on a state space, take them already in that state space's axes. Every propagation (envelope, covariance,
/// Monte Carlo, hence budget and allowance) is derived from it: the generic propagation
/// (detail/generic_propagation.hpp) integrates exactly these matrices, and the hand-tuned kernels of
/// the article model (detail/article_kernels.hpp) are tested against it.
///
/// Design note.
/// - Models. `article`: the article's nine states in the flat, non-rotating geographic frame (docs/model.md
///   section 3, signs of docs/conventions.md):
///       dV' = dalpha x f_g - C_gb e_a,   dS' = dV,   dalpha' = C_gb e_g.
///   `local_level` (local_level_dynamics, navigation.hpp): NED on WGS-84 with Earth rate, transport
///   rate, Coriolis, normal gravity and the chosen vertical channel; ten states (the nine and the
///   integrator of the baro loop).
/// - The sensor-error input. In the model's body axes, per sensor axis (docs/conventions.md):
///       e_a = (dK + M_a) u_a + b_a + B_a + R_a t + K_a sqrt(t) + n_a / (2 sqrt(t))
///       e_g = (dC + M_g) w   + b_g + B_g + R_g t + K_g sqrt(t) + n_g / (2 sqrt(t))
///   u_a is the specific force f_b or the kinematic acceleration a_b, w the rate the gyros sense. The
///   state space carries these inputs (f_b, a_b, w) beside F and G. The last two terms are the
///   article's envelope of the random walks; in covariance mode they are white noise of PSD n^2 and a
///   rate random walk of PSD K^2 instead (sensor_white_noise_psd).
/// - Quantization is an output error: the reported state gets G (Q_a, Q_g) (it lands where the
///   integrated sensor error lands).

#include <array>
#include <cmath>
#include <string>
#include <type_traits>

#include <Eigen/Core>

#include "allanins/errors.hpp"
#include "allanins/navigation.hpp"
#include "allanins/sensor_errors.hpp"
#include "allanins/trajectory.hpp"
#include "allanins/units.hpp"

namespace allanins {

/// @brief The nine navigation error states: dV (m/s), dS (m), dalpha (rad), in the model's frame.
template <typename Scalar>
using Vector9 = Eigen::Matrix<Scalar, 9, 1>;
/// @brief 9 x 9 matrices over the error states (covariance, transition matrix).
template <typename Scalar>
using Matrix9 = Eigen::Matrix<Scalar, 9, 9>;
/// @brief n x 9 histories, one row per time, columns dV (0-2), dS (3-5), dalpha (6-8).
template <typename Scalar>
using StateHistory = Eigen::Matrix<Scalar, Eigen::Dynamic, 9, Eigen::RowMajor>;

using Vector9d = Vector9<double>;
using Vector9f = Vector9<float>;
using Matrix9d = Matrix9<double>;
using Matrix9f = Matrix9<float>;

/// @brief Index of the first component of each state block in Vector9.
enum StateBlock : int { velocity_block = 0, position_block = 3, attitude_block = 6 };

/// @brief The error model of a propagation.
enum class ErrorModel {
    article,      ///< the article's flat, non-rotating frame (x north / along track, y up, z east)
    local_level,  ///< NED on WGS-84 with Earth rate, transport rate, Coriolis, gravity, Schuler feedback
};

/// @brief The state-space form of the error model at one instant: x' = F x + G e, e = (e_a, e_g) in
/// body axes, and the inputs that the scale-factor and misalignment errors multiply.
template <typename Scalar, int N>
struct ErrorStateSpace {
    static_assert(std::is_floating_point_v<Scalar>, "ErrorStateSpace: Scalar must be floating point");
    static constexpr int states = N;  ///< number of states (9: article; 10: local-level)
    using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
    Eigen::Matrix<Scalar, N, N> F = Eigen::Matrix<Scalar, N, N>::Zero();  ///< state matrix, 1/s and mixed units
    Eigen::Matrix<Scalar, N, 6> G = Eigen::Matrix<Scalar, N, 6>::Zero();  ///< input matrix of (e_a, e_g)
    Vector3 f_b = Vector3::Zero();      ///< specific force, body axes, m/s^2
    Vector3 a_b = Vector3::Zero();      ///< kinematic acceleration, body axes, m/s^2
    Vector3 omega_b = Vector3::Zero();  ///< the rate the gyros sense (that dC and M_g multiply), rad/s
};

/// @brief The article model at one trajectory sample (docs/model.md section 3, docs/conventions.md):
/// F = [0 0 -[f_g x]; I 0 0; 0 0 0], G = [-C_gb 0; 0 0; 0 C_gb] over (dV, dS, dalpha), f_g = C_gb f_b.
/// @param s         the sample (C_gb, f_b in m/s^2, omega_b in rad/s).
/// @param gravity_g gravity in the geographic frame, m/s^2 (gives a_b = f_b + C_gb^T g_g).
template <typename Scalar>
ErrorStateSpace<Scalar, 9> article_dynamics(const TrajectorySample<Scalar>& s,
                                            const Eigen::Matrix<Scalar, 3, 1>& gravity_g) {
    ErrorStateSpace<Scalar, 9> ss;
    const Eigen::Matrix<Scalar, 3, 1> f = s.C_gb * s.f_b;
    Eigen::Matrix<Scalar, 3, 3> fx;
    fx << Scalar(0), -f(2), f(1), f(2), Scalar(0), -f(0), -f(1), f(0), Scalar(0);
    ss.F.template block<3, 3>(velocity_block, attitude_block) = -fx;  // dalpha x f = -[f x] dalpha
    ss.F.template block<3, 3>(position_block, velocity_block).setIdentity();
    ss.G.template block<3, 3>(velocity_block, 0) = -s.C_gb;
    ss.G.template block<3, 3>(attitude_block, 3) = s.C_gb;
    ss.f_b = s.f_b;
    ss.a_b = s.f_b + s.C_gb.transpose() * gravity_g;
    ss.omega_b = s.omega_b;
    return ss;
}

/// @brief The vertical channel of the local-level model.
enum class VerticalChannel {
    free,  ///< pure inertial: unstable through the free-air gravity gradient (as in physics)
    baro,  ///< damped by a barometric altimeter: the standard third-order loop (gains in ModelOptions)
    held,  ///< vertical velocity and position errors held at zero (an external height source)
};

/// @brief The error model and its options.
///
/// The baro loop (Widnall and Sinha, "Optimizing the gains of the baro-inertial vertical channel",
/// J. Guidance and Control 3(2), 1980; Titterton and Weston 2nd ed. 8.4) feeds the difference between
/// inertial and baro height back: with a perfect altimeter the height error dh obeys
///     dh' = dv_up - k1 dh,   dv_up' = ... - k2 dh - b,   b' = k3 dh,
/// whose characteristic polynomial is s^3 + k1 s^2 + (k2 - 2 g / R) s + k3. The defaults place a
/// triple pole at -1/tau with tau = 100 s: k1 = 3/tau, k2 = 3/tau^2 + 2 g0 / R0, k3 = 1/tau^3.
template <typename Scalar>
struct ModelOptions {
    ErrorModel model = ErrorModel::article;          ///< the error model
    VerticalChannel vertical = VerticalChannel::free;  ///< local-level: the vertical channel
    bool earth_rate = true;                          ///< local-level: include the Earth rate (false: a non-rotating Earth)
    Scalar baro_k1 = Scalar(3e-2);                   ///< baro loop gain on the height error, 1/s
    Scalar baro_k2 = Scalar(3e-4 + 2 * units::g0 / 6371000.0);  ///< gain into the vertical acceleration, 1/s^2
    Scalar baro_k3 = Scalar(1e-6);                   ///< gain of the acceleration-correction integrator, 1/s^3

    /// @throws allanins::invalid_argument for unknown enumerators or baro gains that are not finite and > 0.
    void validate() const {
        ALLANINS_CHECK(model == ErrorModel::article || model == ErrorModel::local_level, "ModelOptions: unknown model ",
                       static_cast<int>(model));
        ALLANINS_CHECK(vertical == VerticalChannel::free || vertical == VerticalChannel::baro ||
                           vertical == VerticalChannel::held,
                       "ModelOptions: unknown vertical channel ", static_cast<int>(vertical));
        ALLANINS_CHECK(std::isfinite(baro_k1) && baro_k1 > Scalar(0), "ModelOptions: baro_k1 must be finite and > 0 1/s, got ", baro_k1);
        ALLANINS_CHECK(std::isfinite(baro_k2) && baro_k2 > Scalar(0), "ModelOptions: baro_k2 must be finite and > 0 1/s^2, got ", baro_k2);
        ALLANINS_CHECK(std::isfinite(baro_k3) && baro_k3 > Scalar(0), "ModelOptions: baro_k3 must be finite and > 0 1/s^3, got ", baro_k3);
    }
};

/// @brief Index of the baro loop's integrator (the tenth state of the local-level model).
inline constexpr int baro_state = 9;

/// @brief The local-level model at one navigation sample: ten states over NED, x = (dV, dS, psi, b)
/// with dV the velocity error (m/s), dS the position error north / east / down (m: dS_N = (R_N + h)
/// dL, dS_E = (R_E + h) cos L dlon, dS_D = -dh), psi the attitude error (rad; computed C_nb =
/// (I + [psi x]) true C_nb) and b the baro loop's acceleration correction (m/s^2). All errors are
/// computed minus true; the sensor errors enter with a plus (sensor output = truth + error).
///
///     dV'   = -[f_n x] psi + C_nb e_a - (2 w_ie + w_en) x dV - (2 dw_ie + dw_en) x v + dg
///     psi'  = C_nb e_g - w_in x psi - (dw_ie + dw_en)
///     dS_N' = dV_N + v_N dS_D / (R_N + h) - v_D dS_N / (R_N + h)
///     dS_E' = dV_E + v_E tan L dS_N / (R_N + h) + v_E dS_D / (R_E + h) - v_D dS_E / (R_E + h)
///             - v_N tan L dS_E / (R_N + h)
///     dS_D' = dV_D
///
/// with dw_ie = W (-sin L, 0, -cos L) dL, dw_en the first-order change of w_en with dV, dL and dh,
/// and dg = (0, 0, d gamma/dh dh + d gamma/dL dL) (Groves 2nd ed. 14.2.4, written out with the
/// position error in metres; the radii's change with latitude is neglected). The Schuler loop
/// closes through dw_en: psi_E' contains dV_N / (R_N + h), dV_N' contains -g psi_E.
/// Vertical channel: `free` as written (dV_D' contains -2 g / R dS_D... with the sign of the free-air
/// gradient: unstable); `baro` adds dS_D' -= k1 dS_D, dV_D' += -k2 dS_D + b, b' = -k3 dS_D; `held`
/// zeroes the rows of dV_D and dS_D.
template <typename Scalar>
ErrorStateSpace<Scalar, 10> local_level_dynamics(const NavigationSample<Scalar>& s, const ModelOptions<Scalar>& o) {
    using M3 = Eigen::Matrix3d;
    using V3 = Eigen::Vector3d;
    auto skew = [](const V3& a) {
        M3 A;
        A << 0, -a(2), a(1), a(2), 0, -a(0), -a(1), a(0), 0;
        return A;
    };
    const double L = s.lat, h = s.alt;
    const double Rn = meridian_radius(L) + h, Re = transverse_radius(L) + h;
    const double tl = std::tan(L), cl = std::cos(L), sl = std::sin(L);
    const double W = o.earth_rate ? wgs84::omega_ie : 0.0;
    const V3 v = s.v_n.template cast<double>();
    const M3 C = s.C_nb.template cast<double>();
    const V3 f_n = C * s.f_b.template cast<double>();
    const V3 w_ie(W * cl, 0, -W * sl);
    const V3 w_en(v(1) / Re, -v(0) / Rn, -v(1) * tl / Re);
    // first-order changes with (dV, dS): dL = dS_N / Rn, dh = -dS_D
    M3 Dv_en = M3::Zero();  // d w_en / d dV
    Dv_en(0, 1) = 1 / Re;
    Dv_en(1, 0) = -1 / Rn;
    Dv_en(2, 1) = -tl / Re;
    M3 Ds_en = M3::Zero();  // d w_en / d dS
    Ds_en.col(0) = V3(0, 0, -v(1) / (Re * cl * cl)) / Rn;
    Ds_en.col(2) = -V3(-v(1) / (Re * Re), v(0) / (Rn * Rn), v(1) * tl / (Re * Re));
    M3 Ds_ie = M3::Zero();  // d w_ie / d dS
    Ds_ie.col(0) = V3(-W * sl, 0, -W * cl) / Rn;
    Eigen::Matrix<double, 10, 10> F = Eigen::Matrix<double, 10, 10>::Zero();
    // velocity
    F.block<3, 3>(0, 6) = -skew(f_n);
    F.block<3, 3>(0, 0) = -skew(2 * w_ie + w_en) + skew(v) * Dv_en;
    F.block<3, 3>(0, 3) = skew(v) * (2 * Ds_ie + Ds_en);
    F(2, 3) += normal_gravity_dlat(L, h) / Rn;
    F(2, 5) += -normal_gravity_dh(L, h);
    // position
    F(3, 0) = 1;
    F(3, 5) += v(0) / Rn;
    F(3, 3) += -v(2) / Rn;
    F(4, 1) = 1;
    F(4, 3) += v(1) * tl / Rn;
    F(4, 5) += v(1) / Re;
    F(4, 4) += -v(2) / Re - v(0) * tl / Rn;
    F(5, 2) = 1;
    // attitude
    F.block<3, 3>(6, 6) = -skew(w_ie + w_en);
    F.block<3, 3>(6, 0) = -Dv_en;
    F.block<3, 3>(6, 3) = -(Ds_ie + Ds_en);
    Eigen::Matrix<double, 10, 6> G = Eigen::Matrix<double, 10, 6>::Zero();
    G.block<3, 3>(0, 0) = C;
    G.block<3, 3>(6, 3) = C;
    switch (o.vertical) {
        case VerticalChannel::free: break;
        case VerticalChannel::baro:
            F(5, 5) -= double(o.baro_k1);
            F(2, 5) -= double(o.baro_k2);
            F(2, baro_state) += 1;
            F(baro_state, 5) = -double(o.baro_k3);
            break;
        case VerticalChannel::held:
            F.row(2).setZero();
            F.row(5).setZero();
            G.row(2).setZero();
            G.row(5).setZero();
            break;
    }
    ErrorStateSpace<Scalar, 10> ss;
    ss.F = F.cast<Scalar>();
    ss.G = G.cast<Scalar>();
    ss.f_b = s.f_b;
    ss.a_b = s.f_b + s.C_nb.transpose() * Eigen::Matrix<Scalar, 3, 1>(Scalar(0), Scalar(0), Scalar(normal_gravity(L, h)));
    ss.omega_b = s.omega_ib_b;
    return ss;
}

/// The instances compiled into liballanins (src/propagation_double.cpp, src/propagation_float.cpp).
#define ALLANINS_DYNAMICS_INSTANCES(X, S)                                                                 \
    X ErrorStateSpace<S, 9> article_dynamics<S>(const TrajectorySample<S>&, const Eigen::Matrix<S, 3, 1>&); \
    X ErrorStateSpace<S, 10> local_level_dynamics<S>(const NavigationSample<S>&, const ModelOptions<S>&);
#if !defined(ALLANINS_HEADER_ONLY)
ALLANINS_DYNAMICS_INSTANCES(extern template, double)
ALLANINS_DYNAMICS_INSTANCES(extern template, float)
#endif

/// @brief Names of the axes of the nine reported states for a model: ("north", "east", "down") for
/// local-level, ("x north / along track", "y up", "z east") for the article's geographic frame.
inline std::array<const char*, 3> model_frame_axes(ErrorModel m) {
    if (m == ErrorModel::local_level) return {"north", "east", "down"};
    return {"x north / along track", "y up", "z east"};
}

namespace detail {

/// Keeps Scalar out of template argument deduction (so Eigen::Ref parameters accept plain matrices).
template <typename S>
struct ins_type_identity {
    using type = S;
};
template <typename S>
using ins_nd = typename ins_type_identity<S>::type;

template <typename Scalar>
using ins_vec3 = Eigen::Matrix<Scalar, 3, 1>;
template <typename Scalar>
using ins_mat3 = Eigen::Matrix<Scalar, 3, 3>;

/// Body-axis error terms of one run, assembled once.
template <typename Scalar>
struct ins_terms {
    ins_mat3<Scalar> A_a = ins_mat3<Scalar>::Zero(), A_g = ins_mat3<Scalar>::Zero();
    ins_vec3<Scalar> c_a = ins_vec3<Scalar>::Zero(), c_g = ins_vec3<Scalar>::Zero();  // constant parts
    ins_vec3<Scalar> R_a = ins_vec3<Scalar>::Zero(), R_g = ins_vec3<Scalar>::Zero();  // x t
    ins_vec3<Scalar> K_a = ins_vec3<Scalar>::Zero(), K_g = ins_vec3<Scalar>::Zero();  // x sqrt(t)
    ins_vec3<Scalar> n_a = ins_vec3<Scalar>::Zero(), n_g = ins_vec3<Scalar>::Zero();  // x 1/(2 sqrt(t))
    ins_vec3<Scalar> Q_a = ins_vec3<Scalar>::Zero(), Q_g = ins_vec3<Scalar>::Zero();  // output offsets
    bool kinematic = false;
    bool gyro_matrix = false;
};

/// Envelope terms of every source (with_noise: include VRW/ARW and RRW envelopes and quantization).
template <typename Scalar>
ins_terms<Scalar> ins_make_terms(const SensorErrors<Scalar>& s, bool with_noise) {
    ins_terms<Scalar> T;
    T.A_a = s.accel_scale_factor + s.accel_misalignment;
    T.A_g = s.gyro_scale_factor + s.gyro_misalignment;
    T.c_a = s.accel_bias + s.accel_bias_instability;
    T.c_g = s.gyro_bias + s.gyro_bias_instability;
    T.R_a = s.accel_trend;
    T.R_g = s.gyro_trend;
    if (with_noise) {
        T.K_a = s.accel_rrw;
        T.K_g = s.gyro_rrw;
        T.n_a = s.accel_vrw;
        T.n_g = s.gyro_arw;
        T.Q_a = s.accel_quantization;
        T.Q_g = s.gyro_quantization;
    }
    T.kinematic = s.accel_scale_factor_input == ScaleFactorInput::kinematic_acceleration;
    T.gyro_matrix = !T.A_g.isZero(Scalar(0));
    return T;
}

/// The smooth part of the sensor-error input at time t (every term but n / (2 sqrt(t))).
template <typename Scalar, int N>
Eigen::Matrix<Scalar, 6, 1> ins_smooth_input(const ins_terms<Scalar>& T, const ErrorStateSpace<Scalar, N>& ss,
                                             Scalar t) {
    const Scalar r = std::sqrt(t);
    Eigen::Matrix<Scalar, 6, 1> e;
    e.template head<3>() = T.A_a * (T.kinematic ? ss.a_b : ss.f_b) + T.c_a + t * T.R_a + r * T.K_a;
    e.template tail<3>() = T.A_g * ss.omega_b + T.c_g + t * T.R_g + r * T.K_g;
    return e;
}

/// The coefficients n = (n_a, n_g) of the singular term n / (2 sqrt(t)).
template <typename Scalar>
Eigen::Matrix<Scalar, 6, 1> ins_singular_input(const ins_terms<Scalar>& T) {
    Eigen::Matrix<Scalar, 6, 1> n;
    n << T.n_a, T.n_g;
    return n;
}

}  // namespace detail

/// @brief The sensor-error input e(t) = (e_a, e_g) of the envelope model at time t > 0 since the start
/// (docs/conventions.md): e_a in m/s^2, e_g in rad/s, random walks as their envelope. `sensor` is in
/// the body axes and sign of the state space `ss`: as given for local_level_dynamics, article_frame(s)
/// for article_dynamics.
/// @throws allanins::invalid_argument for t <= 0 or non-finite (the envelope term is singular at 0),
/// or invalid sensor errors.
template <typename Scalar, int N>
Eigen::Matrix<Scalar, 6, 1> sensor_error_input(const SensorErrors<Scalar>& sensor, const ErrorStateSpace<Scalar, N>& ss,
                                               detail::ins_nd<Scalar> t) {
    ALLANINS_CHECK(std::isfinite(t) && t > Scalar(0), "sensor_error_input: t must be finite and > 0 s, got ", t);
    sensor.validate();
    const detail::ins_terms<Scalar> T = detail::ins_make_terms(sensor, true);
    return detail::ins_smooth_input(T, ss, t) + detail::ins_singular_input(T) / (Scalar(2) * std::sqrt(t));
}

/// @brief The white-noise PSD of e in covariance mode, diag(n_a^2, n_g^2) ((m/s)^2/s, rad^2/s).
template <typename Scalar>
Eigen::Matrix<Scalar, 6, 1> sensor_white_noise_psd(const SensorErrors<Scalar>& sensor) {
    Eigen::Matrix<Scalar, 6, 1> q;
    q << sensor.accel_vrw.cwiseAbs2(), sensor.gyro_arw.cwiseAbs2();
    return q;
}

/// @brief The PSD of the white noise driving the rate random walks, diag(K_a^2, K_g^2).
template <typename Scalar>
Eigen::Matrix<Scalar, 6, 1> sensor_rate_random_walk_psd(const SensorErrors<Scalar>& sensor) {
    Eigen::Matrix<Scalar, 6, 1> q;
    q << sensor.accel_rrw.cwiseAbs2(), sensor.gyro_rrw.cwiseAbs2();
    return q;
}

/// @brief The quantization output offset of the reported states, G (Q_a, Q_g) (envelope: a signed
/// offset; covariance: G diag(Q^2) G^T is added to the reported covariance). `sensor` in the axes of
/// `ss`, as for sensor_error_input.
template <typename Scalar, int N>
Eigen::Matrix<Scalar, N, 1> quantization_offset(const SensorErrors<Scalar>& sensor, const ErrorStateSpace<Scalar, N>& ss) {
    Eigen::Matrix<Scalar, 6, 1> q;
    q << sensor.accel_quantization, sensor.gyro_quantization;
    return ss.G * q;
}

}  // namespace allanins
