#pragma once
/// @file
/// @brief The strapdown INS (SINS) error model of MODEL.md sections 3-5: nine error states in the
/// geographic frame driven by sensor errors along a trajectory; deterministic envelope (the article's
/// model), covariance propagation (the true 1-sigma of the same linear model driven by white noise),
/// error budget, allowance (the inverse question) and Monte Carlo.
///
/// Design note.
/// - States x = (dV, dS, dalpha): velocity error (m/s), position error (m), small attitude error
///   (rad), all in the geographic frame (docs/conventions.md). The model (article eq. 1, signs fixed as
///   in MODEL.md section 4):
///       dV'     = dalpha x f_g - C_gb e_a(t),        f_g = C_gb f_b
///       dS'     = dV
///       dalpha' = C_gb e_g(t)
///   with the accelerometer error e_a (m/s^2) and gyro error e_g (rad/s) in body axes:
///       e_a = (dK + M_a) u_a + b_a + B_a + R_a t + [K_a sqrt(t) + n_a / (2 sqrt(t))]
///       e_g = (dC + M_g) omega_b + b_g + B_g + R_g t + [K_g sqrt(t) + n_g / (2 sqrt(t))]
///   where u_a is the specific force f_b or (paper scenario) the kinematic acceleration, dK/dC the
///   scale-factor matrices, M the misalignment / non-orthogonality matrices, b the constant biases, B the
///   bias instabilities, R the trends (rate ramps), K the rate random walks, n the VRW / ARW. The bracket
///   is the envelope of the random walks: d/dt(n sqrt(t)) = n / (2 sqrt(t)), d/dt(2/3 K t^(3/2)) = K sqrt(t).
///   Quantization (Q, rad or m/s) does not accumulate: it is added to the reported attitude and
///   velocity error, dalpha += C_gb Q_g, dV -= C_gb Q_a.
/// - The singular forcing n / (2 sqrt(t)): the envelope is integrated in the variable u = sqrt(t)
///   (dt = 2 u du), which turns n / (2 sqrt(t)) dt into n du, so the right-hand side is smooth in u:
///       dx/du = 2 u (A(t) x + r(t)) + s(t),  s = (-C_gb n_a, 0, C_gb n_g).
///   Classic RK4 (rk4.hpp) steps from u_k = sqrt(t_k) to u_{k+1} on the requested time grid, each step
///   split so that no sub-step in u exceeds dt / 2 (only the first second is split), so the solution
///   converges at 4th order in dt from t = 0.
/// - Covariance mode: white VRW / ARW of PSD n^2 and rate random walks (two extra 3-state blocks,
///   only when K != 0) propagate through the Lyapunov equation P' = F P + P F^T + G Qc G^T by RK4 in t
///   (smooth: P grows like t); every other source is a random constant of 1-sigma equal to its given
///   value, independent per sensor axis (bias instability is treated as a random constant over the run),
///   whose response is the deterministic response; quantization adds Q^2 to the reported variances.
/// - The model is linear in the sources, so each source's own run gives the error budget, and the
///   contributions add up to the full run to rounding.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <random>
#include <string>
#include <type_traits>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "allanins/errors.hpp"
#include "allanins/rk4.hpp"
#include "allanins/trajectory.hpp"

namespace allanins {

/// @brief The nine error states: dV (m/s), dS (m), dalpha (rad), geographic frame.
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

/// @brief What the accelerometer scale-factor and misalignment errors multiply.
enum class ScaleFactorInput {
    specific_force,          ///< the whole sensed specific force f_b (physical; the default)
    kinematic_acceleration,  ///< the kinematic acceleration a_b = f_b + C_gb^T g_g (the paper scenario)
};

/// @brief The sensor error sources, each a separate term of the budget.
enum class ErrorSource : int {
    accel_scale_factor = 0,  ///< dK, dimensionless matrix
    accel_misalignment,      ///< M_a, rad (off-diagonal)
    accel_bias,              ///< constant bias b_a, m/s^2
    accel_bias_instability,  ///< B_a, m/s^2
    accel_trend,             ///< rate ramp R_a, m/s^3
    accel_vrw,               ///< velocity random walk n_a, m/s/sqrt(s)
    accel_rrw,               ///< rate random walk K_a, m/s^2/sqrt(s)
    accel_quantization,      ///< velocity quantization Q_a, m/s
    gyro_scale_factor,       ///< dC, dimensionless matrix
    gyro_misalignment,       ///< M_g, rad (off-diagonal)
    gyro_bias,               ///< constant drift b_g, rad/s
    gyro_bias_instability,   ///< B_g, rad/s
    gyro_trend,              ///< rate ramp R_g, rad/s^2
    gyro_arw,                ///< angle random walk n_g, rad/sqrt(s)
    gyro_rrw,                ///< rate random walk K_g, rad/s/sqrt(s)
    gyro_quantization,       ///< angle quantization Q_g, rad
};
/// @brief Number of ErrorSource values.
inline constexpr int error_source_count = 16;

/// @brief Snake-case name of a source ("gyro_arw", ...), as used by the Python surface.
inline const char* error_source_name(ErrorSource s) {
    static constexpr std::array<const char*, error_source_count> names = {
        "accel_scale_factor", "accel_misalignment", "accel_bias", "accel_bias_instability",
        "accel_trend",        "accel_vrw",          "accel_rrw",  "accel_quantization",
        "gyro_scale_factor",  "gyro_misalignment",  "gyro_bias",  "gyro_bias_instability",
        "gyro_trend",         "gyro_arw",           "gyro_rrw",   "gyro_quantization"};
    const int i = static_cast<int>(s);
    ALLANINS_CHECK(i >= 0 && i < error_source_count, "error_source_name: unknown source ", i);
    return names[static_cast<std::size_t>(i)];
}

/// @brief How the model treats a source in covariance mode.
enum class SourceKind {
    random_constant,  ///< systematic: deterministic response, a random constant in covariance mode
    white,            ///< white rate noise (VRW, ARW): n / (2 sqrt(t)) envelope, PSD n^2
    random_walk,      ///< rate random walk: K sqrt(t) envelope, integrated white noise of PSD K^2
    quantization,     ///< non-accumulating output error
};
/// @brief The kind of a source.
inline SourceKind error_source_kind(ErrorSource s) {
    switch (s) {
        case ErrorSource::accel_vrw:
        case ErrorSource::gyro_arw: return SourceKind::white;
        case ErrorSource::accel_rrw:
        case ErrorSource::gyro_rrw: return SourceKind::random_walk;
        case ErrorSource::accel_quantization:
        case ErrorSource::gyro_quantization: return SourceKind::quantization;
        default: return SourceKind::random_constant;
    }
}

/// @brief Sensor errors of one IMU, SI units, body (sensor) axes. Every field defaults to zero.
/// Each accelerometer / gyro error vector has one component per sensor axis; the matrices act on the
/// sensor input (row i: the error of sensor i).
template <typename Scalar_>
struct SensorErrors {
    static_assert(std::is_floating_point_v<Scalar_>, "SensorErrors: Scalar must be floating point");
    using Scalar = Scalar_;
    using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
    using Matrix3 = Eigen::Matrix<Scalar, 3, 3>;

    Matrix3 accel_scale_factor = Matrix3::Zero();   ///< dK, dimensionless (0.001 = 0.1 %); full 3x3 allowed.
    Matrix3 accel_misalignment = Matrix3::Zero();   ///< M_a, rad, zero diagonal (axis misalignment / non-orthogonality).
    Vector3 accel_bias = Vector3::Zero();           ///< constant (systematic) bias b_a, m/s^2.
    Vector3 accel_bias_instability = Vector3::Zero();  ///< B_a, m/s^2 (>= 0).
    Vector3 accel_trend = Vector3::Zero();          ///< rate ramp R_a, m/s^3.
    Vector3 accel_vrw = Vector3::Zero();            ///< velocity random walk n_a, m/s/sqrt(s) (>= 0).
    Vector3 accel_rrw = Vector3::Zero();            ///< rate random walk K_a, m/s^2/sqrt(s) (>= 0).
    Vector3 accel_quantization = Vector3::Zero();   ///< velocity quantization Q_a, m/s (>= 0).
    Matrix3 gyro_scale_factor = Matrix3::Zero();    ///< dC, dimensionless; full 3x3 allowed.
    Matrix3 gyro_misalignment = Matrix3::Zero();    ///< M_g, rad, zero diagonal.
    Vector3 gyro_bias = Vector3::Zero();            ///< constant drift b_g, rad/s.
    Vector3 gyro_bias_instability = Vector3::Zero();  ///< B_g, rad/s (>= 0).
    Vector3 gyro_trend = Vector3::Zero();           ///< rate ramp R_g, rad/s^2.
    Vector3 gyro_arw = Vector3::Zero();             ///< angle random walk n_g, rad/sqrt(s) (>= 0).
    Vector3 gyro_rrw = Vector3::Zero();             ///< rate random walk K_g, rad/s/sqrt(s) (>= 0).
    Vector3 gyro_quantization = Vector3::Zero();    ///< angle quantization Q_g, rad (>= 0).
    /// What dK and M_a multiply (specific force by default).
    ScaleFactorInput accel_scale_factor_input = ScaleFactorInput::specific_force;

    /// @brief Checks every field.
    /// @throws allanins::invalid_argument naming the field for a non-finite value, a negative noise
    /// coefficient (B, n, K, Q) or a misalignment matrix with a non-zero diagonal.
    void validate() const {
        check_finite(accel_scale_factor, "accel_scale_factor");
        check_finite(accel_misalignment, "accel_misalignment");
        check_finite(accel_bias, "accel_bias");
        check_finite(accel_trend, "accel_trend");
        check_finite(gyro_scale_factor, "gyro_scale_factor");
        check_finite(gyro_misalignment, "gyro_misalignment");
        check_finite(gyro_bias, "gyro_bias");
        check_finite(gyro_trend, "gyro_trend");
        check_nonneg(accel_bias_instability, "accel_bias_instability");
        check_nonneg(accel_vrw, "accel_vrw");
        check_nonneg(accel_rrw, "accel_rrw");
        check_nonneg(accel_quantization, "accel_quantization");
        check_nonneg(gyro_bias_instability, "gyro_bias_instability");
        check_nonneg(gyro_arw, "gyro_arw");
        check_nonneg(gyro_rrw, "gyro_rrw");
        check_nonneg(gyro_quantization, "gyro_quantization");
        for (int i = 0; i < 3; ++i) {
            ALLANINS_CHECK(accel_misalignment(i, i) == Scalar(0), "SensorErrors: accel_misalignment(", i, ",", i,
                           ") must be 0 (put axis scale errors in accel_scale_factor), got ", accel_misalignment(i, i));
            ALLANINS_CHECK(gyro_misalignment(i, i) == Scalar(0), "SensorErrors: gyro_misalignment(", i, ",", i,
                           ") must be 0 (put axis scale errors in gyro_scale_factor), got ", gyro_misalignment(i, i));
        }
        ALLANINS_CHECK(accel_scale_factor_input == ScaleFactorInput::specific_force ||
                           accel_scale_factor_input == ScaleFactorInput::kinematic_acceleration,
                       "SensorErrors: unknown accel_scale_factor_input ", static_cast<int>(accel_scale_factor_input));
    }

    /// @brief The vector field of a vector source, or the matrix of a matrix source (as a 3x3 with the
    /// vector on the diagonal for vector sources). For generic per-source code.
    Matrix3 source_matrix(ErrorSource s) const {
        switch (s) {
            case ErrorSource::accel_scale_factor: return accel_scale_factor;
            case ErrorSource::accel_misalignment: return accel_misalignment;
            case ErrorSource::gyro_scale_factor: return gyro_scale_factor;
            case ErrorSource::gyro_misalignment: return gyro_misalignment;
            default: return vector_ref(const_cast<SensorErrors&>(*this), s).asDiagonal();
        }
    }

    /// @brief True when the source is entirely zero.
    bool source_is_zero(ErrorSource s) const { return source_matrix(s).isZero(Scalar(0)); }

    /// @brief A copy in which only source s is kept (scaled by factor), every other source zero; the
    /// scale-factor input choice is kept.
    SensorErrors only(ErrorSource s, Scalar factor = Scalar(1)) const {
        SensorErrors out;
        out.accel_scale_factor_input = accel_scale_factor_input;
        out.add_scaled(*this, s, factor);
        return out;
    }

    /// @brief A copy in which only sensor axis `axis` (0..2) of source s is kept (for a matrix source:
    /// row `axis`, the errors of sensor `axis`).
    SensorErrors only_axis(ErrorSource s, int axis) const {
        ALLANINS_CHECK(axis >= 0 && axis < 3, "SensorErrors::only_axis: axis must be 0, 1 or 2, got ", axis);
        SensorErrors out = only(s);
        if (is_matrix_source(s)) {
            Matrix3& M = matrix_ref(out, s);
            for (int r = 0; r < 3; ++r)
                if (r != axis) M.row(r).setZero();
        } else {
            Vector3& v = vector_ref(out, s);
            for (int r = 0; r < 3; ++r)
                if (r != axis) v(r) = Scalar(0);
        }
        return out;
    }

    /// @brief A copy with source s multiplied by factor.
    SensorErrors scaled(ErrorSource s, Scalar factor) const {
        SensorErrors out = *this;
        if (is_matrix_source(s))
            matrix_ref(out, s) *= factor;
        else
            vector_ref(out, s) *= factor;
        return out;
    }

    /// @brief True for the sources stored as 3x3 matrices (scale factors, misalignments).
    static bool is_matrix_source(ErrorSource s) {
        return s == ErrorSource::accel_scale_factor || s == ErrorSource::accel_misalignment ||
               s == ErrorSource::gyro_scale_factor || s == ErrorSource::gyro_misalignment;
    }

private:
    void add_scaled(const SensorErrors& from, ErrorSource s, Scalar factor) {
        if (is_matrix_source(s))
            matrix_ref(*this, s) = factor * matrix_ref(const_cast<SensorErrors&>(from), s);
        else
            vector_ref(*this, s) = factor * vector_ref(const_cast<SensorErrors&>(from), s);
    }
    static Matrix3& matrix_ref(SensorErrors& e, ErrorSource s) {
        switch (s) {
            case ErrorSource::accel_scale_factor: return e.accel_scale_factor;
            case ErrorSource::accel_misalignment: return e.accel_misalignment;
            case ErrorSource::gyro_scale_factor: return e.gyro_scale_factor;
            default: return e.gyro_misalignment;
        }
    }
    static Vector3& vector_ref(SensorErrors& e, ErrorSource s) {
        switch (s) {
            case ErrorSource::accel_bias: return e.accel_bias;
            case ErrorSource::accel_bias_instability: return e.accel_bias_instability;
            case ErrorSource::accel_trend: return e.accel_trend;
            case ErrorSource::accel_vrw: return e.accel_vrw;
            case ErrorSource::accel_rrw: return e.accel_rrw;
            case ErrorSource::accel_quantization: return e.accel_quantization;
            case ErrorSource::gyro_bias: return e.gyro_bias;
            case ErrorSource::gyro_bias_instability: return e.gyro_bias_instability;
            case ErrorSource::gyro_trend: return e.gyro_trend;
            case ErrorSource::gyro_arw: return e.gyro_arw;
            case ErrorSource::gyro_rrw: return e.gyro_rrw;
            case ErrorSource::gyro_quantization: return e.gyro_quantization;
            default:
                detail::throw_invalid("SensorErrors: source ", static_cast<int>(s), " is not a vector source");
        }
    }
    template <typename M>
    static void check_finite(const M& m, const char* name) {
        ALLANINS_CHECK(m.allFinite(), "SensorErrors: ", name, " must be finite");
    }
    static void check_nonneg(const Vector3& v, const char* name) {
        ALLANINS_CHECK(v.allFinite(), "SensorErrors: ", name, " must be finite");
        ALLANINS_CHECK((v.array() >= Scalar(0)).all(), "SensorErrors: ", name, " must be >= 0, got (", v(0), ", ",
                       v(1), ", ", v(2), ")");
    }
};

/// @name Unit conversions (MODEL.md section 2)
/// @{
/// @brief deg/sqrt(h) -> rad/sqrt(s).
inline constexpr double deg_per_sqrt_h = 3.14159265358979323846 / 180.0 / 60.0;
/// @brief m/s/sqrt(h) -> m/s/sqrt(s).
inline constexpr double m_per_s_per_sqrt_h = 1.0 / 60.0;
/// @brief deg/h -> rad/s.
inline constexpr double deg_per_h = 3.14159265358979323846 / 180.0 / 3600.0;
/// @brief arcmin -> rad.
inline constexpr double arcmin = 3.14159265358979323846 / 180.0 / 60.0;
/// @}

/// @brief The article's sensor errors (MODEL.md sections 2 and 4), SI: Table 2 bias instabilities
/// (as da, dw) and VRW / ARW, scale factors dK = dC = 0.001 on every axis acting on the kinematic
/// acceleration; everything else zero. With PaperTrajectory the envelope gives |dS| = (32.6, 32.4,
/// 29.8) m at 100 s and (1091.9, 868.6, 644.0) m at 600 s, within 12 % of the article's Table 3
/// ((31.11, 33.99, 26.65) and (1005.61, 878.86, 589.27) m), which no reading of the article reproduces
/// exactly (MODEL.md section 4).
template <typename Scalar>
SensorErrors<Scalar> paper_sensor_errors() {
    using V = typename SensorErrors<Scalar>::Vector3;
    using M = typename SensorErrors<Scalar>::Matrix3;
    SensorErrors<Scalar> s;
    s.accel_scale_factor = M::Identity() * Scalar(0.001);
    s.gyro_scale_factor = M::Identity() * Scalar(0.001);
    s.accel_bias_instability = V(Scalar(3.4345e-3), Scalar(3.4428e-3), Scalar(3.4472e-3));
    s.gyro_bias_instability = V(Scalar(1.8792e-2 * deg_per_h), Scalar(2.0605e-2 * deg_per_h), Scalar(4.0154e-2 * deg_per_h));
    s.accel_vrw = V(Scalar(1.2997 * m_per_s_per_sqrt_h), Scalar(1.3055 * m_per_s_per_sqrt_h), Scalar(1.3086 * m_per_s_per_sqrt_h));
    s.gyro_arw = V(Scalar(0.021115 * deg_per_sqrt_h), Scalar(0.037593 * deg_per_sqrt_h), Scalar(0.0416113 * deg_per_sqrt_h));
    s.accel_scale_factor_input = ScaleFactorInput::kinematic_acceleration;
    return s;
}

/// @brief Propagation mode.
enum class PropagationMode {
    envelope,    ///< the article's deterministic model: random walks as their 1-sigma envelope, signed sum
    covariance,  ///< the true 1-sigma: white-noise-driven covariance plus random constants
};

/// @brief The time grid of a propagation.
template <typename Scalar>
struct PropagationOptions {
    Scalar t_end = Scalar(600);    ///< duration of autonomous operation, s (> 0); a multiple of dt.
    Scalar dt = Scalar(0.01);      ///< step, s (> 0).
    std::size_t output_stride = 1; ///< store every output_stride-th step (the last step is always stored).

    /// @brief Number of steps, t_end / dt.
    /// @throws allanins::invalid_argument for a non-positive or non-finite t_end or dt, a t_end that is
    /// not a whole number of steps (to 1e-6 of a step), or output_stride == 0.
    std::size_t steps() const {
        ALLANINS_CHECK(std::isfinite(dt) && dt > Scalar(0), "PropagationOptions: dt must be finite and > 0 s, got ", dt);
        ALLANINS_CHECK(std::isfinite(t_end) && t_end > Scalar(0), "PropagationOptions: t_end must be finite and > 0 s, got ", t_end);
        ALLANINS_CHECK(output_stride > 0, "PropagationOptions: output_stride must be >= 1, got ", output_stride);
        const double n = std::round(double(t_end) / double(dt));
        ALLANINS_CHECK(n >= 1 && std::abs(double(t_end) / double(dt) - n) < 1e-6 * std::max(1.0, n) && n < 1e9,
                       "PropagationOptions: t_end must be a whole number of steps dt, got t_end = ", t_end, " s, dt = ", dt, " s");
        return static_cast<std::size_t>(n);
    }
};

/// @brief A propagated error history.
template <typename Scalar>
struct Propagation {
    PropagationMode mode = PropagationMode::envelope;
    Eigen::Matrix<Scalar, Eigen::Dynamic, 1> t;  ///< output times since start, s.
    /// Envelope: the signed states. Covariance: the 1-sigma of each state (square root of the diagonal).
    StateHistory<Scalar> x;
    /// Covariance mode: the full 9x9 covariance at the last time (m/s, m, rad squared). Envelope: x x^T there.
    Matrix9<Scalar> P_end = Matrix9<Scalar>::Zero();

    /// @brief The states at time t_q (s), linearly interpolated between stored times (exact on them).
    /// @throws allanins::invalid_argument if t_q is outside [t.front(), t.back()] or not finite.
    Vector9<Scalar> at(Scalar t_q) const {
        ALLANINS_CHECK(t.size() > 0, "Propagation::at: empty result");
        const Scalar eps = Scalar(1e-9) * std::max(Scalar(1), std::abs(t(t.size() - 1)));
        ALLANINS_CHECK(std::isfinite(t_q) && t_q >= t(0) - eps && t_q <= t(t.size() - 1) + eps,
                       "Propagation::at: time ", t_q, " s outside [", t(0), ", ", t(t.size() - 1), "] s");
        const Scalar* b = t.data();
        const Scalar* e = b + t.size();
        const Scalar* it = std::lower_bound(b, e, t_q);
        if (it == e) return x.row(t.size() - 1).transpose();
        const Eigen::Index i1 = it - b;
        if (i1 == 0 || std::abs(*it - t_q) <= eps) return x.row(i1).transpose();
        const Eigen::Index i0 = i1 - 1;
        const Scalar w = (t_q - t(i0)) / (t(i1) - t(i0));
        return ((Scalar(1) - w) * x.row(i0) + w * x.row(i1)).transpose();
    }
    /// @brief Velocity error history (n x 3, m/s).
    auto dV() const { return x.template middleCols<3>(velocity_block); }
    /// @brief Position error history (n x 3, m).
    auto dS() const { return x.template middleCols<3>(position_block); }
    /// @brief Attitude error history (n x 3, rad).
    auto dalpha() const { return x.template middleCols<3>(attitude_block); }
};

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

/// Largest sub-step in u = sqrt(t) for a time step dt: dt / 2 (in s^(1/2) for dt in s), so that only
/// the steps within the first second are split; keeps the global error O(dt^4).
template <typename Scalar>
inline Scalar ins_max_du(Scalar dt) {
    return dt / Scalar(2);
}

/// One output step of the sqrt(t) scheme: RK4 in u from sqrt(k dt) to sqrt((k + 1) dt), split into
/// sub-steps of at most ins_max_du(dt), which happens only within the first second. u advances by the
/// same rounding as rk4_step's last stage, so the next step's first stage finds its inputs cached.
template <typename Scalar, typename Rhs, typename X>
ALLANINS_RK4_INLINE void ins_sqrt_t_step(Rhs&& rhs, Scalar& u, X& x, std::size_t k, Scalar dt) {
    const Scalar u0 = u;
    const Scalar u1 = std::sqrt(static_cast<Scalar>(k + 1) * dt);
    const Scalar span = u1 - u0;
    const Scalar du_max = ins_max_du(dt);
    const std::size_t m = span > du_max ? static_cast<std::size_t>(std::ceil(span / du_max)) : std::size_t(1);
    for (std::size_t j = 1; j <= m; ++j) {
        const Scalar target = (j == m) ? u1 : u0 + span * static_cast<Scalar>(j) / static_cast<Scalar>(m);
        const Scalar h = target - u;
        x = rk4_step(rhs, u, x, h);
        u = u + h;
    }
}

/// Envelope runs of m = columns sets of terms at once (one trajectory sampling for all), in the
/// variable u = sqrt(t): dX/du = 2u (A(t) X + R(t)) + S(t). Column j of the 9 x m state is the run of
/// terms[j]. Cols = 1 (a single run, fixed size) or Eigen::Dynamic.
/// Most columns of a batch (stack storage, no heap allocation per RK4 stage): 10 systematic sources
/// x 3 axes = 30, or the 16 sources of a budget.
inline constexpr int ins_max_batch = 32;

template <typename Scalar, int Cols>
class ins_envelope_batch {
public:
    static constexpr int MaxCols = Cols == Eigen::Dynamic ? ins_max_batch : Cols;
    using State = Eigen::Matrix<Scalar, 9, Cols, 0, 9, MaxCols>;
    using Block = Eigen::Matrix<Scalar, 3, Cols, 0, 3, MaxCols>;

    ins_envelope_batch(const Trajectory<Scalar>& traj, const std::vector<ins_terms<Scalar>>& terms, Scalar t_start)
        : traj_(traj), terms_(terms), t_start_(t_start), m_(static_cast<Eigen::Index>(terms.size())) {
        ALLANINS_ASSERT(Cols == Eigen::Dynamic || Cols == m_);
        ALLANINS_CHECK(m_ >= 1 && m_ <= MaxCols, "ins_envelope_batch: between 1 and ", MaxCols, " columns, got ", m_);
        Ra_.resize(3, m_); Ka_.resize(3, m_); Na_.resize(3, m_); Rg_.resize(3, m_); Kg_.resize(3, m_); Ng_.resize(3, m_);
        ca_.resize(3, m_); cg_.resize(3, m_); Qa_.resize(3, m_); Qg_.resize(3, m_);
        E0a_.setZero(3, m_); E0g_.setZero(3, m_); qV_.setZero(3, m_); qA_.setZero(3, m_);
        for (Eigen::Index j = 0; j < m_; ++j) {
            const ins_terms<Scalar>& T = terms_[static_cast<std::size_t>(j)];
            ca_.col(j) = T.c_a; cg_.col(j) = T.c_g; Ra_.col(j) = T.R_a; Rg_.col(j) = T.R_g;
            Ka_.col(j) = T.K_a; Kg_.col(j) = T.K_g; Na_.col(j) = T.n_a; Ng_.col(j) = T.n_g;
            Qa_.col(j) = T.Q_a; Qg_.col(j) = T.Q_g;
            any_gyro_matrix_ = any_gyro_matrix_ || T.gyro_matrix;
            any_q_ = any_q_ || !T.Q_a.isZero(Scalar(0)) || !T.Q_g.isZero(Scalar(0));
        }
        constant_ = traj.inputs_constant();
        if (constant_) {
            sample_inputs(Scalar(0));
            // rotate every time-invariant column once: the forcing is then a few vector operations
            E0a_ = C_ * E0a_; E0g_ = C_ * E0g_;
            Ra_ = C_ * Ra_; Rg_ = C_ * Rg_; Ka_ = C_ * Ka_; Kg_ = C_ * Kg_; Na_ = C_ * Na_; Ng_ = C_ * Ng_;
        }
    }

    /// Runs n_steps of dt from zero errors; observer(k, t_k, X_k) with quantization offsets added.
    /// The scheme: RK4 from u_k = sqrt(t_k) to u_{k+1}, split into sub-steps of at most ins_max_du(dt).
    template <typename Observer>
    void run(Scalar dt, std::size_t n_steps, Observer&& observer) {
        auto rhs = [this](Scalar u, const State& X) -> State {
            forcing(u);
            const Scalar two_u = Scalar(2) * u;
            State D(9, m_);
            D.template topRows<3>().noalias() = (-two_u) * (fx_ * X.template bottomRows<3>());
            D.template topRows<3>() += qV_;
            D.template middleRows<3>(3) = two_u * X.template topRows<3>();
            D.template bottomRows<3>() = qA_;
            return D;
        };
        State X = State::Zero(9, m_);
        observer(std::size_t(0), Scalar(0), static_cast<const State&>(X));
        Scalar u = Scalar(0);
        for (std::size_t k = 0; k < n_steps; ++k) {
            ins_sqrt_t_step(rhs, u, X, k, dt);
            const Scalar t_k = static_cast<Scalar>(k + 1) * dt;
            if (any_q_) {
                forcing(u);
                State Y = X;
                Y.template topRows<3>().noalias() -= C_ * Qa_;
                Y.template bottomRows<3>().noalias() += C_ * Qg_;
                observer(k + 1, t_k, static_cast<const State&>(Y));
            } else {
                observer(k + 1, t_k, static_cast<const State&>(X));
            }
        }
    }

private:
    void sample_inputs(Scalar t) {
        const TrajectorySample<Scalar> s = traj_.sample(t_start_ + t);
        C_ = s.C_gb;
        const ins_vec3<Scalar> f = s.C_gb * s.f_b;
        fx_ << Scalar(0), -f(2), f(1), f(2), Scalar(0), -f(0), -f(1), f(0), Scalar(0);
        const ins_vec3<Scalar> ua = traj_.kinematic_acceleration_b(s);
        for (Eigen::Index j = 0; j < m_; ++j) {
            const ins_terms<Scalar>& T = terms_[static_cast<std::size_t>(j)];
            E0a_.col(j).noalias() = T.A_a * (T.kinematic ? ua : s.f_b);
            E0g_.col(j).noalias() = T.gyro_matrix ? ins_vec3<Scalar>(T.A_g * s.omega_b) : ins_vec3<Scalar>::Zero();
        }
        E0a_ += ca_;
        E0g_ += cg_;
    }
    /// q_V = -C (2u e_a + n_a), q_alpha = C (2u e_g + n_g) at t = u^2, cached for repeated u.
    void forcing(Scalar u) {
        if (u == cached_u_) return;
        cached_u_ = u;
        const Scalar t = u * u, two_u = Scalar(2) * u;
        if (constant_) {  // columns already rotated
            qV_ = -(two_u * (E0a_ + t * Ra_ + u * Ka_) + Na_);
            qA_ = two_u * (E0g_ + t * Rg_ + u * Kg_) + Ng_;
        } else {
            sample_inputs(t);
            qV_.noalias() = -(C_ * (two_u * (E0a_ + t * Ra_ + u * Ka_) + Na_));
            qA_.noalias() = C_ * (two_u * (E0g_ + t * Rg_ + u * Kg_) + Ng_);
        }
    }

    const Trajectory<Scalar>& traj_;
    std::vector<ins_terms<Scalar>> terms_;
    Scalar t_start_;
    Eigen::Index m_;
    bool constant_ = false, any_gyro_matrix_ = false, any_q_ = false;
    Scalar cached_u_ = std::numeric_limits<Scalar>::quiet_NaN();
    ins_mat3<Scalar> C_ = ins_mat3<Scalar>::Identity(), fx_ = ins_mat3<Scalar>::Zero();
    Block ca_, cg_, Ra_, Ka_, Na_, Rg_, Kg_, Ng_, Qa_, Qg_, E0a_, E0g_, qV_, qA_;
};

/// The nine states as three 3-vectors: RK4 over this struct compiles to plain scalar code (faster
/// than a 9-vector whose 3-blocks are written one by one, which defeats store forwarding).
template <typename Scalar, int Cols = 1>
struct ins_state {
    Eigen::Matrix<Scalar, 3, Cols> V, S, A;
};
template <typename Scalar, int Cols>
ALLANINS_RK4_INLINE ins_state<Scalar, Cols> operator+(const ins_state<Scalar, Cols>& a, const ins_state<Scalar, Cols>& b) {
    return {a.V + b.V, a.S + b.S, a.A + b.A};
}
template <typename Scalar, int Cols>
ALLANINS_RK4_INLINE ins_state<Scalar, Cols> operator*(Scalar k, const ins_state<Scalar, Cols>& a) {
    return {k * a.V, k * a.S, k * a.A};
}

/// The nine states as a flat array, with element-wise operators written out: the hot loop of the
/// time-invariant envelope then needs no Eigen assignment kernel to be inlined (in a large translation
/// unit the compiler stops inlining those, which costs about 3x).
template <typename Scalar, int N>
struct ins_flat {
    Scalar v[N];
};
template <typename Scalar, int N>
ALLANINS_RK4_INLINE ins_flat<Scalar, N> operator+(const ins_flat<Scalar, N>& a, const ins_flat<Scalar, N>& b) {
    ins_flat<Scalar, N> r;
    for (int i = 0; i < N; ++i) r.v[i] = a.v[i] + b.v[i];
    return r;
}
template <typename Scalar, int N>
ALLANINS_RK4_INLINE ins_flat<Scalar, N> operator*(Scalar k, const ins_flat<Scalar, N>& a) {
    ins_flat<Scalar, N> r;
    for (int i = 0; i < N; ++i) r.v[i] = k * a.v[i];
    return r;
}
template <typename Scalar>
using ins_flat9 = ins_flat<Scalar, 9>;

/// Envelope run of one term set on the grid t_k = k dt, k = 0..n; observer(k, t_k, x_k) (Vector9) with
/// quantization offsets added. Same scheme as ins_envelope_batch.
template <typename Scalar, typename Observer>
void ins_envelope_kernel(const Trajectory<Scalar>& traj, const ins_terms<Scalar>& T, Scalar t_start, Scalar dt,
                         std::size_t n_steps, Observer&& observer) {
    using V3 = ins_vec3<Scalar>;
    using St = ins_state<Scalar>;
    // Time-invariant inputs: the forcing is a polynomial in u (coefficients rotated and doubled once),
    // evaluated inline by Horner at every stage (cheaper than caching it); flat scalar state.
    struct RhsConst {
        Scalar f[3], e0a[3], e0g[3], Ra[3], Ka[3], Na[3], Rg[3], Kg[3], Ng[3];
        ins_mat3<Scalar> C;
        ALLANINS_RK4_INLINE ins_flat9<Scalar> operator()(Scalar u, const ins_flat9<Scalar>& x) const {
            const Scalar two_u = Scalar(2) * u;
            const Scalar* A = x.v + 6;
            const Scalar cr[3] = {A[1] * f[2] - A[2] * f[1], A[2] * f[0] - A[0] * f[2], A[0] * f[1] - A[1] * f[0]};
            ins_flat9<Scalar> d;
            for (int i = 0; i < 3; ++i) {
                d.v[i] = two_u * cr[i] - (Na[i] + u * (e0a[i] + u * (Ka[i] + u * Ra[i])));
                d.v[3 + i] = two_u * x.v[i];
                d.v[6 + i] = Ng[i] + u * (e0g[i] + u * (Kg[i] + u * Rg[i]));
            }
            return d;
        }
    };
    // Time-varying inputs: sample the trajectory once per distinct stage time (stages 2 and 3 share one,
    // stage 1 is the previous stage 4).
    struct RhsSampled {
        const Trajectory<Scalar>* traj;
        const ins_terms<Scalar>* T;
        Scalar t_start;
        ins_mat3<Scalar> C = ins_mat3<Scalar>::Identity();
        V3 f_g = V3::Zero(), qV = V3::Zero(), qA = V3::Zero();
        Scalar cached_u = std::numeric_limits<Scalar>::quiet_NaN();
        void forcing(Scalar u) {
            if (u == cached_u) return;
            cached_u = u;
            const Scalar t = u * u, two_u = Scalar(2) * u;
            const TrajectorySample<Scalar> s = traj->sample(t_start + t);
            C = s.C_gb;
            f_g.noalias() = s.C_gb * s.f_b;
            V3 ea = T->A_a * (T->kinematic ? traj->kinematic_acceleration_b(s) : s.f_b);
            ea += T->c_a + t * T->R_a + u * T->K_a;
            V3 eg = T->c_g + t * T->R_g + u * T->K_g;
            if (T->gyro_matrix) eg.noalias() += T->A_g * s.omega_b;
            qV.noalias() = -(C * (two_u * ea + T->n_a));
            qA.noalias() = C * (two_u * eg + T->n_g);
        }
        ALLANINS_RK4_INLINE St operator()(Scalar u, const St& x) {
            forcing(u);
            const Scalar two_u = Scalar(2) * u;
            return {two_u * x.A.cross(f_g) + qV, two_u * x.V, qA};
        }
        const ins_mat3<Scalar>& C_at(Scalar u) {
            forcing(u);
            return C;
        }
    };
    const bool has_q = !T.Q_a.isZero(Scalar(0)) || !T.Q_g.isZero(Scalar(0));
    // state access: Eigen 3-vector state or flat array
    auto get = [](const auto& x, int block) -> V3 {
        if constexpr (std::is_same_v<std::decay_t<decltype(x)>, St>)
            return block == 0 ? x.V : (block == 1 ? x.S : x.A);
        else
            return V3(x.v[3 * block], x.v[3 * block + 1], x.v[3 * block + 2]);
    };
    auto loop = [&](auto& rhs, auto x, auto&& C_at) {
        Vector9<Scalar> y = Vector9<Scalar>::Zero();
        observer(std::size_t(0), Scalar(0), static_cast<const Vector9<Scalar>&>(y));
        Scalar u = Scalar(0);
        for (std::size_t k = 0; k < n_steps; ++k) {
            ins_sqrt_t_step(rhs, u, x, k, dt);
            if (has_q) {
                const ins_mat3<Scalar> C = C_at(u);
                y << get(x, 0) - C * T.Q_a, get(x, 1), get(x, 2) + C * T.Q_g;
            } else {
                y << get(x, 0), get(x, 1), get(x, 2);
            }
            observer(k + 1, static_cast<Scalar>(k + 1) * dt, static_cast<const Vector9<Scalar>&>(y));
        }
    };
    if (traj.inputs_constant()) {
        const TrajectorySample<Scalar> s = traj.sample(t_start);
        const ins_mat3<Scalar> C = s.C_gb;
        V3 e0a = T.A_a * (T.kinematic ? traj.kinematic_acceleration_b(s) : s.f_b) + T.c_a;
        V3 e0g = T.c_g;
        if (T.gyro_matrix) e0g += T.A_g * s.omega_b;
        RhsConst rhs;
        rhs.C = C;
        auto put = [](Scalar* dst, const V3& v) {
            for (int i = 0; i < 3; ++i) dst[i] = v(i);
        };
        put(rhs.f, C * s.f_b);
        put(rhs.e0a, Scalar(2) * (C * e0a));
        put(rhs.e0g, Scalar(2) * (C * e0g));
        put(rhs.Ra, Scalar(2) * (C * T.R_a));
        put(rhs.Ka, Scalar(2) * (C * T.K_a));
        put(rhs.Na, C * T.n_a);
        put(rhs.Rg, Scalar(2) * (C * T.R_g));
        put(rhs.Kg, Scalar(2) * (C * T.K_g));
        put(rhs.Ng, C * T.n_g);
        ins_flat9<Scalar> x0{};
        loop(rhs, x0, [&](Scalar) { return C; });
    } else {
        RhsSampled rhs{&traj, &T, t_start};
        loop(rhs, St{V3::Zero(), V3::Zero(), V3::Zero()}, [&](Scalar u) { return rhs.C_at(u); });
    }
}

/// Cols envelope runs at once for time-invariant inputs (Horner forcing inline, fixed-size 3 x Cols
/// blocks, no allocation); observer(k, t_k, X_k) with X_k 9 x Cols. Same scheme as ins_envelope_kernel
/// (quantization terms ignored: used for the random-constant components only).
template <int Cols, typename Scalar, typename Observer>
void ins_envelope_const_multi(const Trajectory<Scalar>& traj, const std::vector<ins_terms<Scalar>>& terms,
                              Scalar t_start, Scalar dt, std::size_t n_steps, Observer&& observer) {
    // flat state: column j holds (dV, dS, dalpha) at 9 j .. 9 j + 8, i.e. a column-major 9 x Cols matrix
    using St = ins_flat<Scalar, 9 * Cols>;
    using Co = ins_flat<Scalar, 3 * Cols>;
    struct Rhs {
        Scalar f[3];
        Co e0a, e0g, Ra, Rg;  // random constants and trends only: no random-walk terms
        ALLANINS_RK4_INLINE St operator()(Scalar u, const St& x) const {
            const Scalar two_u = Scalar(2) * u;
            St d;
            for (int j = 0; j < Cols; ++j) {
                const Scalar* X = x.v + 9 * j;
                Scalar* D = d.v + 9 * j;
                const Scalar* A = X + 6;
                const Scalar cr[3] = {A[1] * f[2] - A[2] * f[1], A[2] * f[0] - A[0] * f[2], A[0] * f[1] - A[1] * f[0]};
                for (int i = 0; i < 3; ++i) {
                    const int c = 3 * j + i;
                    const Scalar uu = u * u;
                    D[i] = two_u * cr[i] - u * (e0a.v[c] + uu * Ra.v[c]);
                    D[3 + i] = two_u * X[i];
                    D[6 + i] = u * (e0g.v[c] + uu * Rg.v[c]);
                }
            }
            return d;
        }
    };
    ALLANINS_ASSERT(terms.size() == std::size_t(Cols));
    const TrajectorySample<Scalar> s = traj.sample(t_start);
    const ins_mat3<Scalar> C = s.C_gb;
    const ins_vec3<Scalar> f = C * s.f_b;
    Rhs rhs;
    for (int i = 0; i < 3; ++i) rhs.f[i] = f(i);
    const ins_vec3<Scalar> ua_kin = traj.kinematic_acceleration_b(s);
    auto put = [](Co& dst, int j, const ins_vec3<Scalar>& v) {
        for (int i = 0; i < 3; ++i) dst.v[3 * j + i] = v(i);
    };
    for (int j = 0; j < Cols; ++j) {
        const ins_terms<Scalar>& T = terms[static_cast<std::size_t>(j)];
        ins_vec3<Scalar> e0a = T.A_a * (T.kinematic ? ua_kin : s.f_b) + T.c_a;
        ins_vec3<Scalar> e0g = T.c_g;
        if (T.gyro_matrix) e0g += T.A_g * s.omega_b;
        put(rhs.e0a, j, Scalar(2) * (C * e0a));
        put(rhs.e0g, j, Scalar(2) * (C * e0g));
        ALLANINS_ASSERT(T.K_a.isZero() && T.K_g.isZero() && T.n_a.isZero() && T.n_g.isZero());
        put(rhs.Ra, j, Scalar(2) * (C * T.R_a));
        put(rhs.Rg, j, Scalar(2) * (C * T.R_g));
    }
    St x{};
    using Out = Eigen::Matrix<Scalar, 9, Cols>;
    observer(std::size_t(0), Scalar(0), static_cast<const Out&>(Out(Eigen::Map<const Out>(x.v))));
    Scalar u = Scalar(0);
    for (std::size_t k = 0; k < n_steps; ++k) {
        ins_sqrt_t_step(rhs, u, x, k, dt);
        const Out X = Eigen::Map<const Out>(x.v);
        observer(k + 1, static_cast<Scalar>(k + 1) * dt, X);
    }
}

/// Envelope runs of several term sets at once; observer(k, t_k, X_k) with X_k 9 x terms.size().
template <typename Scalar, typename Observer>
void ins_envelope_batch_kernel(const Trajectory<Scalar>& traj, const std::vector<ins_terms<Scalar>>& terms,
                               Scalar t_start, Scalar dt, std::size_t n_steps, Observer&& observer) {
    ins_envelope_batch<Scalar, Eigen::Dynamic> batch(traj, terms, t_start);
    batch.run(dt, n_steps, std::forward<Observer>(observer));
}

/// Selects every stride-th step and the last one of a pass k = 0..n (called with increasing k; no
/// division per step). One object per pass.
struct ins_stride {
    std::size_t stride, n, next = 0;
    bool operator()(std::size_t k) {
        if (k == next) {
            next += stride;
            return true;
        }
        return k == n;
    }
    static Eigen::Index rows(std::size_t n, std::size_t stride) {
        return static_cast<Eigen::Index>(n / stride + 1 + (n % stride != 0 ? 1 : 0));
    }
};

/// Sizes p for a run (keeps its storage when the size is unchanged: no new allocation).
template <typename Scalar>
void ins_prepare(Propagation<Scalar>& p, PropagationMode mode, std::size_t n_steps, std::size_t stride) {
    p.mode = mode;
    const Eigen::Index rows = ins_stride::rows(n_steps, stride);
    p.t.resize(rows);
    p.x.resize(rows, 9);
}

template <typename Scalar>
void ins_check_inputs(const Trajectory<Scalar>& traj, const SensorErrors<Scalar>& sensor,
                      const PropagationOptions<Scalar>& opt) {
    sensor.validate();
    opt.steps();
    const Scalar t0 = traj.t_begin();
    ALLANINS_CHECK(std::isfinite(t0), "propagate: trajectory start time must be finite, got ", t0);
    const Scalar slack = Scalar(1e-9) * std::max(Scalar(1), std::abs(opt.t_end));
    ALLANINS_CHECK(t0 + opt.t_end <= traj.t_end() + slack, "propagate: t_end = ", opt.t_end,
                   " s runs past the trajectory's end (it covers ", traj.t_end() - t0, " s from its start)");
}

/// Runs the envelope for the given terms and records it.
template <typename Scalar>
void ins_envelope_record(const Trajectory<Scalar>& traj, const ins_terms<Scalar>& T,
                         const PropagationOptions<Scalar>& opt, Propagation<Scalar>& p) {
    const std::size_t n = opt.steps();
    ins_prepare(p, PropagationMode::envelope, n, opt.output_stride);
    Eigen::Index row = 0;
    ins_stride wants{opt.output_stride, n};
    ins_envelope_kernel(traj, T, traj.t_begin(), opt.dt, n, [&](std::size_t k, Scalar t, const Vector9<Scalar>& x) {
        if (wants(k)) {
            p.t(row) = t;
            p.x.row(row) = x.transpose();
            ++row;
        }
    });
    ALLANINS_ASSERT(row == p.t.size());
    const Vector9<Scalar> last = p.x.row(p.x.rows() - 1).transpose();
    p.P_end = last * last.transpose();
}

/// Lyapunov propagation of the white-noise and random-walk part, state dimension N = 9 (no RRW) or 15
/// (RRW blocks b_a, b_g at 9..14). observer(k, t_k, P_k).
template <int N, typename Scalar, typename Observer>
void ins_lyapunov_kernel(const Trajectory<Scalar>& traj, const ins_vec3<Scalar>& vrw2, const ins_vec3<Scalar>& arw2,
                         const ins_vec3<Scalar>& rrw_a2, const ins_vec3<Scalar>& rrw_g2, Scalar t_start, Scalar dt,
                         std::size_t n_steps, Observer&& observer) {
    static_assert(N == 9 || N == 15, "ins_lyapunov_kernel: N must be 9 or 15");
    using MN = Eigen::Matrix<Scalar, N, N>;
    struct Cache {
        ins_mat3<Scalar> C, fx, QV, Qa;
    } c;
    Scalar cached_t = std::numeric_limits<Scalar>::quiet_NaN();
    auto update = [&](Scalar t) {
        if (t == cached_t) return;
        const TrajectorySample<Scalar> s = traj.sample(t_start + t);
        c.C = s.C_gb;
        const ins_vec3<Scalar> f = s.C_gb * s.f_b;
        c.fx << Scalar(0), -f(2), f(1), f(2), Scalar(0), -f(0), -f(1), f(0), Scalar(0);
        c.QV.noalias() = s.C_gb * vrw2.asDiagonal() * s.C_gb.transpose();
        c.Qa.noalias() = s.C_gb * arw2.asDiagonal() * s.C_gb.transpose();
        cached_t = t;
    };
    auto rhs = [&](Scalar t, const MN& P) -> MN {
        update(t);
        MN FP;
        // dV' = -[f_g x] dalpha - C b_a,  dS' = dV,  dalpha' = C b_g
        FP.template topRows<3>().noalias() = -c.fx * P.template middleRows<3>(6);
        if constexpr (N == 15) FP.template topRows<3>().noalias() -= c.C * P.template middleRows<3>(9);
        FP.template middleRows<3>(3) = P.template topRows<3>();
        if constexpr (N == 15) {
            FP.template middleRows<3>(6).noalias() = c.C * P.template middleRows<3>(12);
            FP.template bottomRows<6>().setZero();
        } else {
            FP.template middleRows<3>(6).setZero();
        }
        MN d = FP + FP.transpose();
        d.template block<3, 3>(0, 0) += c.QV;
        d.template block<3, 3>(6, 6) += c.Qa;
        if constexpr (N == 15) {
            d.template block<3, 3>(9, 9).diagonal() += rrw_a2;
            d.template block<3, 3>(12, 12).diagonal() += rrw_g2;
        }
        return d;
    };
    MN P = MN::Zero();
    observer(std::size_t(0), Scalar(0), static_cast<const MN&>(P));
    Scalar t = Scalar(0);
    for (std::size_t k = 0; k < n_steps; ++k) {
        const Scalar h = static_cast<Scalar>(k + 1) * dt - t;
        P = rk4_step(rhs, t, P, h);
        t = t + h;
        observer(k + 1, t, static_cast<const MN&>(P));
    }
}

/// The six distinct 3x3 blocks of the 9x9 covariance of (dV, dS, dalpha): the white-noise Lyapunov
/// equation written block by block (about 8 times fewer operations than the full 9x9 products):
///   AA' = Q_alpha,  VA' = -[f x] AA,  SA' = VA,
///   VV' = -[f x] VA^T - VA [f x]^T + Q_V,  VS' = -[f x] SA^T + VV,  SS' = VS + VS^T.
template <typename Scalar>
struct ins_cov_blocks {
    ins_mat3<Scalar> VV, VS, VA, SS, SA, AA;
};
template <typename Scalar>
ALLANINS_RK4_INLINE ins_cov_blocks<Scalar> operator+(const ins_cov_blocks<Scalar>& a, const ins_cov_blocks<Scalar>& b) {
    return {a.VV + b.VV, a.VS + b.VS, a.VA + b.VA, a.SS + b.SS, a.SA + b.SA, a.AA + b.AA};
}
template <typename Scalar>
ALLANINS_RK4_INLINE ins_cov_blocks<Scalar> operator*(Scalar k, const ins_cov_blocks<Scalar>& a) {
    return {k * a.VV, k * a.VS, k * a.VA, k * a.SS, k * a.SA, k * a.AA};
}

/// White-noise (VRW, ARW) covariance by blocks; observer(k, t_k, P_k) with P_k the blocks (ins_cov_blocks).
/// The blocks are stepped as one flat array of 54 scalars (6 row-major 3x3 blocks) with the 3x3 products
/// written out, for the reason given at ins_flat.
template <typename Scalar, typename Observer>
void ins_lyapunov_blocks_kernel(const Trajectory<Scalar>& traj, const ins_vec3<Scalar>& vrw2,
                                const ins_vec3<Scalar>& arw2, Scalar t_start, Scalar dt, std::size_t n_steps,
                                Observer&& observer) {
    using M3 = ins_mat3<Scalar>;
    using F = ins_flat<Scalar, 54>;
    enum { VV = 0, VS = 9, VA = 18, SS = 27, SA = 36, AA = 45 };
    // c = a b (transpose_b: c = a b^T), 3x3 row-major
    struct Ops {
        static ALLANINS_RK4_INLINE void mm(const Scalar* a, const Scalar* b, Scalar* c, bool transpose_b) {
            for (int i = 0; i < 3; ++i)
                for (int j = 0; j < 3; ++j) {
                    Scalar acc = Scalar(0);
                    for (int k = 0; k < 3; ++k) acc += a[3 * i + k] * (transpose_b ? b[3 * j + k] : b[3 * k + j]);
                    c[3 * i + j] = acc;
                }
        }
    };
    struct Rhs {
        const Trajectory<Scalar>* traj;
        Scalar t_start;
        bool constant;
        ins_vec3<Scalar> vrw2, arw2;
        Scalar fx[9], QV[9], QA[9];
        Scalar cached_t = std::numeric_limits<Scalar>::quiet_NaN();
        void update(Scalar t) {
            const TrajectorySample<Scalar> s = traj->sample(t_start + t);
            const ins_vec3<Scalar> f = s.C_gb * s.f_b;
            const Scalar fxv[9] = {Scalar(0), -f(2), f(1), f(2), Scalar(0), -f(0), -f(1), f(0), Scalar(0)};
            const M3 qv = s.C_gb * vrw2.asDiagonal() * s.C_gb.transpose();
            const M3 qa = s.C_gb * arw2.asDiagonal() * s.C_gb.transpose();
            for (int i = 0; i < 9; ++i) {
                fx[i] = fxv[i];
                QV[i] = qv(i / 3, i % 3);
                QA[i] = qa(i / 3, i % 3);
            }
        }
        ALLANINS_RK4_INLINE F operator()(Scalar t, const F& P) {
            if (!constant && !(t == cached_t)) {
                update(t);
                cached_t = t;
            }
            F d;
            Scalar fVA[9];
            Ops::mm(fx, P.v + VA, fVA, true);        // [f x] VA^T
            Ops::mm(fx, P.v + AA, d.v + VA, false);  // [f x] AA
            Ops::mm(fx, P.v + SA, d.v + VS, true);   // [f x] SA^T
            for (int i = 0; i < 3; ++i)
                for (int j = 0; j < 3; ++j) {
                    const int ij = 3 * i + j, ji = 3 * j + i;
                    d.v[AA + ij] = QA[ij];
                    d.v[VA + ij] = -d.v[VA + ij];
                    d.v[SA + ij] = P.v[VA + ij];
                    d.v[VV + ij] = QV[ij] - fVA[ij] - fVA[ji];
                    d.v[VS + ij] = P.v[VV + ij] - d.v[VS + ij];
                    d.v[SS + ij] = P.v[VS + ij] + P.v[VS + ji];
                }
            return d;
        }
    };
    Rhs rhs{&traj, t_start, traj.inputs_constant(), vrw2, arw2, {}, {}, {}};
    if (rhs.constant) rhs.update(Scalar(0));
    auto blocks = [](const F& f) {
        ins_cov_blocks<Scalar> b;
        b.VV = Eigen::Map<const Eigen::Matrix<Scalar, 3, 3, Eigen::RowMajor>>(f.v + VV);
        b.VS = Eigen::Map<const Eigen::Matrix<Scalar, 3, 3, Eigen::RowMajor>>(f.v + VS);
        b.VA = Eigen::Map<const Eigen::Matrix<Scalar, 3, 3, Eigen::RowMajor>>(f.v + VA);
        b.SS = Eigen::Map<const Eigen::Matrix<Scalar, 3, 3, Eigen::RowMajor>>(f.v + SS);
        b.SA = Eigen::Map<const Eigen::Matrix<Scalar, 3, 3, Eigen::RowMajor>>(f.v + SA);
        b.AA = Eigen::Map<const Eigen::Matrix<Scalar, 3, 3, Eigen::RowMajor>>(f.v + AA);
        return b;
    };
    F P{};
    observer(std::size_t(0), Scalar(0), blocks(P));
    Scalar t = Scalar(0);
    for (std::size_t k = 0; k < n_steps; ++k) {
        const Scalar h = static_cast<Scalar>(k + 1) * dt - t;
        P = rk4_step(rhs, t, P, h);
        t = t + h;
        observer(k + 1, t, blocks(P));
    }
}

/// The full 9x9 covariance from its blocks.
template <typename Scalar>
Matrix9<Scalar> ins_full_covariance(const ins_cov_blocks<Scalar>& b) {
        Matrix9<Scalar> P;
        P.template block<3, 3>(0, 0) = b.VV;
        P.template block<3, 3>(0, 3) = b.VS;
        P.template block<3, 3>(0, 6) = b.VA;
        P.template block<3, 3>(3, 0) = b.VS.transpose();
        P.template block<3, 3>(3, 3) = b.SS;
        P.template block<3, 3>(3, 6) = b.SA;
        P.template block<3, 3>(6, 0) = b.VA.transpose();
        P.template block<3, 3>(6, 3) = b.SA.transpose();
        P.template block<3, 3>(6, 6) = b.AA;
        return P;
}

/// The systematic (random-constant) components: one per source and sensor axis that is not zero.
template <typename Scalar>
std::vector<SensorErrors<Scalar>> ins_random_constant_components(const SensorErrors<Scalar>& s) {
    std::vector<SensorErrors<Scalar>> out;
    for (int i = 0; i < error_source_count; ++i) {
        const auto src = static_cast<ErrorSource>(i);
        if (error_source_kind(src) != SourceKind::random_constant) continue;
        for (int axis = 0; axis < 3; ++axis) {
            SensorErrors<Scalar> c = s.only_axis(src, axis);
            if (!c.source_is_zero(src)) out.push_back(c);
        }
    }
    return out;
}

/// Covariance run: variance of the white / random-walk part (Lyapunov) plus the random constants plus
/// quantization. Only the sources present in `s` contribute.
template <typename Scalar>
void ins_covariance_record(const Trajectory<Scalar>& traj, const SensorErrors<Scalar>& s,
                           const PropagationOptions<Scalar>& opt, Propagation<Scalar>& p) {
    const std::size_t n = opt.steps();
    const std::size_t stride = opt.output_stride;
    const Scalar t_start = traj.t_begin();
    ins_prepare(p, PropagationMode::covariance, n, stride);
    StateHistory<Scalar>& var = p.x;  // variances first, square-rooted at the end
    var.setZero();
    Matrix9<Scalar> P_end = Matrix9<Scalar>::Zero();

    // 1. white noise and rate random walks
    const ins_vec3<Scalar> vrw2 = s.accel_vrw.cwiseAbs2(), arw2 = s.gyro_arw.cwiseAbs2();
    const ins_vec3<Scalar> ka2 = s.accel_rrw.cwiseAbs2(), kg2 = s.gyro_rrw.cwiseAbs2();
    const bool has_white = !vrw2.isZero(Scalar(0)) || !arw2.isZero(Scalar(0));
    const bool has_rrw = !ka2.isZero(Scalar(0)) || !kg2.isZero(Scalar(0));
    {
        Eigen::Index row = 0;
        ins_stride wants{stride, n};
        auto obs = [&](std::size_t k, Scalar t, const auto& P) {
            if (!wants(k)) return;
            p.t(row) = t;
            var.row(row) += P.diagonal().template head<9>().transpose();
            if (k == n) P_end += P.template topLeftCorner<9, 9>();
            ++row;
        };
        if (has_rrw)
            ins_lyapunov_kernel<15>(traj, vrw2, arw2, ka2, kg2, t_start, opt.dt, n, obs);
        else if (has_white)
            ins_lyapunov_blocks_kernel(traj, vrw2, arw2, t_start, opt.dt, n,
                                       [&](std::size_t k, Scalar t, const ins_cov_blocks<Scalar>& B) {
                                           if (!wants(k)) return;
                                           p.t(row) = t;
                                           var.row(row).template segment<3>(0) += B.VV.diagonal().transpose();
                                           var.row(row).template segment<3>(3) += B.SS.diagonal().transpose();
                                           var.row(row).template segment<3>(6) += B.AA.diagonal().transpose();
                                           if (k == n) P_end += ins_full_covariance(B);
                                           ++row;
                                       });
        else
            for (std::size_t k = 0; k <= n; ++k)  // no white noise: only the time column
                if (wants(k)) p.t(row++) = static_cast<Scalar>(k) * opt.dt;
    }
    // 2. random constants: deterministic response of each component (one batched run), squared
    auto comps = ins_random_constant_components(s);
    if (!comps.empty() && traj.inputs_constant()) {
        // drop the components whose forcing vanishes on this trajectory (e.g. gyro scale factor at omega = 0)
        const TrajectorySample<Scalar> s0 = traj.sample(t_start);
        const ins_vec3<Scalar> ua_kin = traj.kinematic_acceleration_b(s0);
        comps.erase(std::remove_if(comps.begin(), comps.end(),
                                   [&](const SensorErrors<Scalar>& c) {
                                       const ins_terms<Scalar> T = ins_make_terms(c, false);
                                       const ins_vec3<Scalar> ea = T.A_a * (T.kinematic ? ua_kin : s0.f_b) + T.c_a;
                                       const ins_vec3<Scalar> eg = T.A_g * s0.omega_b + T.c_g;
                                       return ea.isZero(Scalar(0)) && eg.isZero(Scalar(0)) && T.R_a.isZero(Scalar(0)) &&
                                              T.R_g.isZero(Scalar(0));
                                   }),
                    comps.end());
    }
    if (!comps.empty() && traj.inputs_constant()) {
        // one pass over fixed-size 3 x Cols blocks (padded with zero terms): unrolled, allocation-free
        auto run_group = [&](auto cols_tag, std::size_t g0) {
            constexpr int Cols = decltype(cols_tag)::value;
            std::vector<ins_terms<Scalar>> terms;
            for (std::size_t j = g0; j < g0 + Cols; ++j)
                terms.push_back(j < comps.size() ? ins_make_terms(comps[j], false) : ins_terms<Scalar>{});
            Eigen::Index row = 0;
            ins_stride wants{stride, n};
            ins_envelope_const_multi<Cols>(traj, terms, t_start, opt.dt, n,
                                           [&](std::size_t k, Scalar, const Eigen::Matrix<Scalar, 9, Cols>& X) {
                                               if (!wants(k)) return;
                                               var.row(row) += X.cwiseAbs2().rowwise().sum().transpose();
                                               if (k == n) P_end += X * X.transpose();
                                               ++row;
                                           });
        };
        for (std::size_t g0 = 0; g0 < comps.size(); g0 += 16) {
            const std::size_t left = comps.size() - g0;
            if (left <= 3)
                run_group(std::integral_constant<int, 3>{}, g0);
            else if (left <= 6)
                run_group(std::integral_constant<int, 6>{}, g0);
            else if (left <= 9)
                run_group(std::integral_constant<int, 9>{}, g0);
            else if (left <= 12)
                run_group(std::integral_constant<int, 12>{}, g0);
            else
                run_group(std::integral_constant<int, 16>{}, g0);
        }
    } else if (!comps.empty()) {
        std::vector<ins_terms<Scalar>> terms;
        for (const auto& c : comps) terms.push_back(ins_make_terms(c, false));
        Eigen::Index row = 0;
        ins_stride wants{stride, n};
        ins_envelope_batch_kernel(traj, terms, t_start, opt.dt, n,
                                  [&](std::size_t k, Scalar, const auto& X) {
                                      if (!wants(k)) return;
                                      var.row(row) += X.cwiseAbs2().rowwise().sum().transpose();
                                      if (k == n) P_end += X * X.transpose();
                                      ++row;
                                  });
    }
    // 3. quantization: non-accumulating output errors of variance Q^2 (rotated to the geographic frame)
    if (!s.accel_quantization.isZero(Scalar(0)) || !s.gyro_quantization.isZero(Scalar(0))) {
        const ins_vec3<Scalar> qa2 = s.accel_quantization.cwiseAbs2(), qg2 = s.gyro_quantization.cwiseAbs2();
        for (Eigen::Index row = 0; row < p.t.size(); ++row) {
            if (p.t(row) <= Scalar(0)) continue;
            const ins_mat3<Scalar> C = traj.sample(t_start + p.t(row)).C_gb;
            const ins_mat3<Scalar> PV = C * qa2.asDiagonal() * C.transpose();
            const ins_mat3<Scalar> Pa = C * qg2.asDiagonal() * C.transpose();
            var.row(row).template segment<3>(0) += PV.diagonal().transpose();
            var.row(row).template segment<3>(6) += Pa.diagonal().transpose();
            if (row == p.t.size() - 1) {
                P_end.template block<3, 3>(0, 0) += PV;
                P_end.template block<3, 3>(6, 6) += Pa;
            }
        }
    }
    var = var.cwiseMax(Scalar(0)).cwiseSqrt();
    p.P_end = P_end;
}

}  // namespace detail

/// @brief The article's deterministic model (MODEL.md section 3): every source's response added with
/// its sign, random walks replaced by their 1-sigma envelope n sqrt(t) (VRW/ARW) and (2/3) K t^(3/2)
/// (RRW), quantization as a constant offset Q.
/// @param traj   the trajectory (sampled at traj.t_begin() + t, t since start).
/// @param sensor sensor errors, SI.
/// @param opt    time grid (t_end, dt, output stride).
/// @return the signed states at t = 0, dt, ..., t_end (every output_stride-th step and the last).
/// @throws allanins::invalid_argument for invalid sensor errors or grid, or a grid beyond the trajectory.
template <typename Scalar>
Propagation<Scalar> propagate_envelope(const Trajectory<Scalar>& traj, const SensorErrors<Scalar>& sensor,
                                       const PropagationOptions<Scalar>& opt = {}) {
    detail::ins_check_inputs(traj, sensor, opt);
    Propagation<Scalar> p;
    detail::ins_envelope_record(traj, detail::ins_make_terms(sensor, true), opt, p);
    return p;
}

/// @brief As propagate_envelope, writing into `out` and reusing its storage when the grid size is
/// unchanged (no allocation in repeated runs, e.g. parameter sweeps).
template <typename Scalar>
void propagate_envelope_into(Propagation<Scalar>& out, const Trajectory<Scalar>& traj,
                             const SensorErrors<Scalar>& sensor, const PropagationOptions<Scalar>& opt = {}) {
    detail::ins_check_inputs(traj, sensor, opt);
    detail::ins_envelope_record(traj, detail::ins_make_terms(sensor, true), opt, out);
}

/// @brief Covariance propagation (MODEL.md section 5): the 1-sigma of each state when VRW, ARW and the
/// rate random walks are white / integrated white noise, the systematic sources random constants of
/// 1-sigma equal to their values (independent per sensor axis), and quantization a white output error
/// of 1-sigma Q.
/// @return 1-sigma histories in x, the full covariance at t_end in P_end.
/// @throws allanins::invalid_argument as propagate_envelope.
template <typename Scalar>
Propagation<Scalar> propagate_covariance(const Trajectory<Scalar>& traj, const SensorErrors<Scalar>& sensor,
                                         const PropagationOptions<Scalar>& opt = {}) {
    detail::ins_check_inputs(traj, sensor, opt);
    Propagation<Scalar> p;
    detail::ins_covariance_record(traj, sensor, opt, p);
    return p;
}

/// @brief As propagate_covariance, writing into `out` and reusing its storage when the grid size is
/// unchanged.
template <typename Scalar>
void propagate_covariance_into(Propagation<Scalar>& out, const Trajectory<Scalar>& traj,
                               const SensorErrors<Scalar>& sensor, const PropagationOptions<Scalar>& opt = {}) {
    detail::ins_check_inputs(traj, sensor, opt);
    detail::ins_covariance_record(traj, sensor, opt, out);
}

/// @brief propagate_envelope or propagate_covariance by mode.
template <typename Scalar>
Propagation<Scalar> propagate(const Trajectory<Scalar>& traj, const SensorErrors<Scalar>& sensor,
                              const PropagationOptions<Scalar>& opt = {},
                              PropagationMode mode = PropagationMode::envelope) {
    ALLANINS_CHECK(mode == PropagationMode::envelope || mode == PropagationMode::covariance,
                   "propagate: unknown mode ", static_cast<int>(mode));
    return mode == PropagationMode::envelope ? propagate_envelope(traj, sensor, opt)
                                             : propagate_covariance(traj, sensor, opt);
}

/// @brief Error budget at chosen times: each non-zero source's own contribution.
template <typename Scalar>
struct ErrorBudget {
    PropagationMode mode = PropagationMode::envelope;
    Eigen::Matrix<Scalar, Eigen::Dynamic, 1> times;  ///< s
    std::vector<ErrorSource> sources;                ///< the non-zero sources, in ErrorSource order
    /// contribution[i]: times x 9; envelope: signed states of source i alone; covariance: its 1-sigma.
    std::vector<StateHistory<Scalar>> contribution;
    /// Envelope: the signed sum of the contributions (= the full run to rounding). Covariance: the
    /// linear sum of the 1-sigmas (a worst case, not a 1-sigma).
    StateHistory<Scalar> sum;
    /// Root-sum-square of the contributions (covariance: the total 1-sigma).
    StateHistory<Scalar> rss;
    /// The full run at the same times (all sources together).
    StateHistory<Scalar> total;
};

/// @brief Runs each non-zero source alone (the model is linear in them) and the full model.
/// @param times output times, s, each in [0, opt.t_end] (grid times give exact values).
/// @throws allanins::invalid_argument as propagate, and for times outside the run or empty times.
template <typename Scalar>
ErrorBudget<Scalar> error_budget(const Trajectory<Scalar>& traj, const SensorErrors<Scalar>& sensor,
                                 const PropagationOptions<Scalar>& opt, PropagationMode mode,
                                 const Eigen::Ref<const Eigen::Matrix<detail::ins_nd<Scalar>, Eigen::Dynamic, 1>>& times) {
    ALLANINS_CHECK(times.size() > 0, "error_budget: need at least one time");
    for (Eigen::Index i = 0; i < times.size(); ++i)
        ALLANINS_CHECK(std::isfinite(times(i)) && times(i) >= Scalar(0) && times(i) <= opt.t_end * (Scalar(1) + Scalar(1e-9)),
                       "error_budget: time ", times(i), " s outside [0, t_end = ", opt.t_end, "] s");
    ErrorBudget<Scalar> b;
    b.mode = mode;
    b.times = times;
    const Eigen::Index nt = times.size();
    auto sample_at = [&](const Propagation<Scalar>& p) {
        StateHistory<Scalar> h(nt, 9);
        for (Eigen::Index i = 0; i < nt; ++i) h.row(i) = p.at(times(i)).transpose();
        return h;
    };
    b.total = sample_at(propagate(traj, sensor, opt, mode));
    b.sum = StateHistory<Scalar>::Zero(nt, 9);
    StateHistory<Scalar> sq = StateHistory<Scalar>::Zero(nt, 9);
    for (int i = 0; i < error_source_count; ++i) {
        const auto src = static_cast<ErrorSource>(i);
        if (sensor.source_is_zero(src)) continue;
        b.sources.push_back(src);
        b.contribution.push_back(sample_at(propagate(traj, sensor.only(src), opt, mode)));
        b.sum += b.contribution.back();
        sq += b.contribution.back().cwiseAbs2();
    }
    b.rss = sq.cwiseSqrt();
    return b;
}

/// @brief The answer to the inverse question at one time.
template <typename Scalar>
struct ErrorAllowance {
    PropagationMode mode = PropagationMode::envelope;
    Scalar time = 0;     ///< T, s
    Scalar limit = 0;    ///< position-error limit, m
    Scalar current = 0;  ///< the position-error measure of the full run at T, m
    std::vector<ErrorSource> sources;  ///< the non-zero sources
    /// factor[i]: the largest factor by which source i alone may be multiplied (the others unchanged)
    /// with the position error at T still within the limit (> 1: it may grow; < 1: it must shrink;
    /// +inf: it does not affect the measure; NaN: the limit is not met even with source i removed).
    std::vector<Scalar> factor;
    /// The factor by which all sources together may be multiplied (limit / current).
    Scalar common_factor = 0;
};

/// @brief For a position-error limit at time T, the factor by which each source may grow or must
/// shrink. The measure is sqrt(sum_i w_i dS_i^2) with axis weights w (default (1, 1, 1): the 3-D
/// position error; (1, 0, 1): horizontal); in envelope mode of the signed sum, in covariance mode of the
/// 1-sigma (variances add).
/// @throws allanins::invalid_argument for a non-positive or non-finite limit, T outside (0, t_end],
/// negative or all-zero weights, or as error_budget.
template <typename Scalar>
ErrorAllowance<Scalar> error_allowance(const Trajectory<Scalar>& traj, const SensorErrors<Scalar>& sensor,
                                       const PropagationOptions<Scalar>& opt, PropagationMode mode, detail::ins_nd<Scalar> T,
                                       detail::ins_nd<Scalar> limit,
                                       const Eigen::Matrix<detail::ins_nd<Scalar>, 3, 1>& weights = Eigen::Matrix<detail::ins_nd<Scalar>, 3, 1>::Ones()) {
    ALLANINS_CHECK(std::isfinite(limit) && limit > Scalar(0), "error_allowance: limit must be finite and > 0 m, got ", limit);
    ALLANINS_CHECK(std::isfinite(T) && T > Scalar(0), "error_allowance: time T must be finite and > 0 s, got ", T);
    ALLANINS_CHECK(weights.allFinite() && (weights.array() >= Scalar(0)).all() && weights.sum() > Scalar(0),
                   "error_allowance: weights must be finite, >= 0 and not all zero, got (", weights(0), ", ",
                   weights(1), ", ", weights(2), ")");
    Eigen::Matrix<Scalar, 1, 1> tt;
    tt(0) = T;
    const ErrorBudget<Scalar> b = error_budget(traj, sensor, opt, mode, tt);
    ErrorAllowance<Scalar> a;
    a.mode = mode;
    a.time = T;
    a.limit = limit;
    a.sources = b.sources;
    const Eigen::Array<Scalar, 3, 1> w = weights.array();
    const Eigen::Array<Scalar, 3, 1> tot = b.total.row(0).template segment<3>(position_block).transpose().array();
    a.current = std::sqrt((w * tot * tot).sum());
    a.common_factor = a.current > Scalar(0) ? limit / a.current : std::numeric_limits<Scalar>::infinity();
    const Scalar nan = std::numeric_limits<Scalar>::quiet_NaN(), inf = std::numeric_limits<Scalar>::infinity();
    for (std::size_t i = 0; i < b.sources.size(); ++i) {
        const Eigen::Array<Scalar, 3, 1> xs =
            b.contribution[i].row(0).template segment<3>(position_block).transpose().array();
        if (mode == PropagationMode::envelope) {
            const Eigen::Array<Scalar, 3, 1> o = tot - xs;  // the others
            const Scalar A = (w * xs * xs).sum(), B = (w * o * xs).sum(), Cq = (w * o * o).sum() - limit * limit;
            if (A == Scalar(0)) {
                a.factor.push_back(Cq <= Scalar(0) ? inf : nan);
                continue;
            }
            const Scalar disc = B * B - A * Cq;
            if (disc < Scalar(0)) {
                a.factor.push_back(nan);
                continue;
            }
            const Scalar k2 = (-B + std::sqrt(disc)) / A;
            a.factor.push_back(k2 >= Scalar(0) ? k2 : nan);
        } else {
            const Scalar vs = (w * xs * xs).sum();
            const Scalar vo = (w * tot * tot).sum() - vs;
            const Scalar room = limit * limit - vo;
            if (room < Scalar(0))
                a.factor.push_back(nan);
            else
                a.factor.push_back(vs > Scalar(0) ? std::sqrt(room / vs) : inf);
        }
    }
    return a;
}

/// @brief Monte Carlo hook: the response of the error model to given per-tick sensor error increments
/// (for example synthesized sensor noise), each held as a constant rate over its tick.
/// @param traj           trajectory.
/// @param opt            time grid; tick i covers [i dt, (i+1) dt].
/// @param dtheta_b       n_steps x 3 gyro angle-increment errors per tick, body axes, rad.
/// @param dv_b           n_steps x 3 accelerometer velocity-increment errors per tick, body axes, m/s.
/// @param observer       callable observer(std::size_t k, Scalar t_k, const Vector9<Scalar>& x_k), k = 0..n_steps.
/// @throws allanins::invalid_argument for wrong shapes or non-finite increments, or as propagate.
template <typename Scalar, typename Observer>
void propagate_increments(const Trajectory<Scalar>& traj, const PropagationOptions<Scalar>& opt,
                          const Eigen::Ref<const Eigen::Matrix<detail::ins_nd<Scalar>, Eigen::Dynamic, 3, Eigen::RowMajor>>& dtheta_b,
                          const Eigen::Ref<const Eigen::Matrix<detail::ins_nd<Scalar>, Eigen::Dynamic, 3, Eigen::RowMajor>>& dv_b,
                          Observer&& observer) {
    detail::ins_check_inputs(traj, SensorErrors<Scalar>{}, opt);
    const std::size_t n = opt.steps();
    ALLANINS_CHECK(static_cast<std::size_t>(dtheta_b.rows()) == n && static_cast<std::size_t>(dv_b.rows()) == n,
                   "propagate_increments: need one row of increments per step (", n, "), got ", dtheta_b.rows(),
                   " and ", dv_b.rows());
    ALLANINS_CHECK(dtheta_b.allFinite() && dv_b.allFinite(), "propagate_increments: increments must be finite");
    using V9 = Vector9<Scalar>;
    using V3 = detail::ins_vec3<Scalar>;
    using St = detail::ins_state<Scalar>;
    struct Rhs {
        const Trajectory<Scalar>* traj;
        Scalar t_start;
        bool constant;
        detail::ins_mat3<Scalar> C = detail::ins_mat3<Scalar>::Identity();
        V3 f_g = V3::Zero(), rate_a_g = V3::Zero(), rate_g_g = V3::Zero();  // rates rotated to g
        V3 rate_a = V3::Zero(), rate_g = V3::Zero();                        // body rates of this tick
        Scalar cached_t = std::numeric_limits<Scalar>::quiet_NaN();
        void sample(Scalar t) {
            const TrajectorySample<Scalar> s = traj->sample(t_start + t);
            C = s.C_gb;
            f_g.noalias() = s.C_gb * s.f_b;
        }
        St operator()(Scalar t, const St& x) {
            if (!constant && !(t == cached_t)) {
                sample(t);
                rate_a_g.noalias() = C * rate_a;
                rate_g_g.noalias() = C * rate_g;
                cached_t = t;
            }
            return {x.A.cross(f_g) - rate_a_g, x.V, rate_g_g};
        }
    };
    Rhs rhs{&traj, traj.t_begin(), traj.inputs_constant()};
    if (rhs.constant) rhs.sample(Scalar(0));
    const Scalar dt = opt.dt, inv_dt = Scalar(1) / opt.dt;
    St x{V3::Zero(), V3::Zero(), V3::Zero()};
    V9 y = V9::Zero();
    observer(std::size_t(0), Scalar(0), static_cast<const V9&>(y));
    Scalar t = Scalar(0);
    for (std::size_t k = 0; k < n; ++k) {
        rhs.rate_g = dtheta_b.row(static_cast<Eigen::Index>(k)).transpose() * inv_dt;
        rhs.rate_a = dv_b.row(static_cast<Eigen::Index>(k)).transpose() * inv_dt;
        if (rhs.constant) {
            rhs.rate_a_g.noalias() = rhs.C * rhs.rate_a;
            rhs.rate_g_g.noalias() = rhs.C * rhs.rate_g;
        } else {
            rhs.cached_t = std::numeric_limits<Scalar>::quiet_NaN();  // new tick: new rates
        }
        const Scalar h = static_cast<Scalar>(k + 1) * dt - t;
        x = rk4_step(rhs, t, x, h);
        t = t + h;
        y << x.V, x.S, x.A;
        observer(k + 1, t, static_cast<const V9&>(y));
    }
}

/// @brief Summary of a Monte Carlo run set.
template <typename Scalar>
struct MonteCarloResult {
    Eigen::Matrix<Scalar, Eigen::Dynamic, 1> times;  ///< s
    StateHistory<Scalar> mean;   ///< sample mean of the states at each time
    StateHistory<Scalar> sigma;  ///< sample standard deviation (n_runs - 1 normalisation)
    /// final[r]: run r's states at the last time (n_runs x 9).
    StateHistory<Scalar> final_states;
    std::size_t runs = 0;
};

/// @brief Monte Carlo with Gaussian sensor noise (std::mt19937_64, std::normal_distribution; run r
/// seeded by seed_seq{seed, r}, so results do not depend on the thread count): per tick dt the gyro
/// angle-increment error n_g sqrt(dt) xi plus the integral of a rate random walk of PSD K_g^2 (exact
/// discretisation, Brownian bridge included), likewise for the accelerometers; every systematic source
/// is a random constant of 1-sigma equal to its value (independent per sensor axis); quantization a
/// white output error of 1-sigma Q. This is the statistical model of propagate_covariance, which it
/// should match within sampling error. Runs in parallel with OpenMP when enabled.
/// @param times output times, s, each a grid time in [0, t_end] (rounded to the nearest grid time).
/// @throws allanins::invalid_argument for n_runs < 2, or as error_budget.
template <typename Scalar>
MonteCarloResult<Scalar> monte_carlo(const Trajectory<Scalar>& traj, const SensorErrors<Scalar>& sensor,
                                     const PropagationOptions<Scalar>& opt, std::size_t n_runs, std::uint64_t seed,
                                     const Eigen::Ref<const Eigen::Matrix<detail::ins_nd<Scalar>, Eigen::Dynamic, 1>>& times) {
    detail::ins_check_inputs(traj, sensor, opt);
    ALLANINS_CHECK(n_runs >= 2, "monte_carlo: need at least 2 runs, got ", n_runs);
    ALLANINS_CHECK(times.size() > 0, "monte_carlo: need at least one output time");
    const std::size_t n = opt.steps();
    const Eigen::Index nt = times.size();
    std::vector<std::size_t> idx(static_cast<std::size_t>(nt));
    for (Eigen::Index i = 0; i < nt; ++i) {
        ALLANINS_CHECK(std::isfinite(times(i)) && times(i) >= Scalar(0) && times(i) <= opt.t_end * (Scalar(1) + Scalar(1e-9)),
                       "monte_carlo: time ", times(i), " s outside [0, t_end = ", opt.t_end, "] s");
        idx[static_cast<std::size_t>(i)] = static_cast<std::size_t>(std::llround(double(times(i)) / double(opt.dt)));
    }
    // Deterministic responses of the random-constant components at the output times.
    const auto comps = detail::ins_random_constant_components(sensor);
    std::vector<StateHistory<Scalar>> comp_resp(comps.size(), StateHistory<Scalar>::Zero(nt, 9));
    if (!comps.empty()) {
        std::vector<detail::ins_terms<Scalar>> terms;
        for (const auto& c : comps) terms.push_back(detail::ins_make_terms(c, false));
        detail::ins_envelope_batch_kernel(traj, terms, traj.t_begin(), opt.dt, n,
                                          [&](std::size_t k, Scalar, const auto& X) {
                                              for (Eigen::Index i = 0; i < nt; ++i)
                                                  if (idx[static_cast<std::size_t>(i)] == k)
                                                      for (std::size_t j = 0; j < comps.size(); ++j)
                                                          comp_resp[j].row(i) = X.col(static_cast<Eigen::Index>(j)).transpose();
                                          });
    }
    std::vector<detail::ins_mat3<Scalar>> C_out(static_cast<std::size_t>(nt));
    for (Eigen::Index i = 0; i < nt; ++i)
        C_out[static_cast<std::size_t>(i)] = traj.sample(traj.t_begin() + static_cast<Scalar>(idx[static_cast<std::size_t>(i)]) * opt.dt).C_gb;

    const bool has_rrw = !sensor.accel_rrw.isZero(Scalar(0)) || !sensor.gyro_rrw.isZero(Scalar(0));
    const bool has_white = !sensor.accel_vrw.isZero(Scalar(0)) || !sensor.gyro_arw.isZero(Scalar(0));
    const bool has_q = !sensor.accel_quantization.isZero(Scalar(0)) || !sensor.gyro_quantization.isZero(Scalar(0));
    const Scalar dt = opt.dt, sdt = std::sqrt(dt);

    MonteCarloResult<Scalar> r;
    r.times = times;
    r.runs = n_runs;
    r.final_states.resize(static_cast<Eigen::Index>(n_runs), 9);
    std::vector<StateHistory<Scalar>> run_out(n_runs);
    const long long nr = static_cast<long long>(n_runs);
#if defined(_OPENMP)
#pragma omp parallel for schedule(dynamic, 1)
#endif
    for (long long run = 0; run < nr; ++run) {
        std::seed_seq ss{static_cast<std::uint32_t>(seed & 0xffffffffu), static_cast<std::uint32_t>(seed >> 32),
                         static_cast<std::uint32_t>(run & 0xffffffff), static_cast<std::uint32_t>(run >> 32)};
        std::mt19937_64 gen(ss);
        std::normal_distribution<Scalar> N01(Scalar(0), Scalar(1));
        StateHistory<Scalar> out = StateHistory<Scalar>::Zero(nt, 9);
        for (const auto& h : comp_resp) out += N01(gen) * h;
        if (has_white || has_rrw) {
            Eigen::Matrix<Scalar, Eigen::Dynamic, 3, Eigen::RowMajor> dth(static_cast<Eigen::Index>(n), 3),
                dv(static_cast<Eigen::Index>(n), 3);
            detail::ins_vec3<Scalar> bg = detail::ins_vec3<Scalar>::Zero(), ba = detail::ins_vec3<Scalar>::Zero();
            const Scalar bridge = dt * sdt / std::sqrt(Scalar(12));
            for (std::size_t k = 0; k < n; ++k) {
                const Eigen::Index kk = static_cast<Eigen::Index>(k);
                for (int a = 0; a < 3; ++a) {
                    Scalar g = sensor.gyro_arw(a) != Scalar(0) ? sensor.gyro_arw(a) * sdt * N01(gen) : Scalar(0);
                    Scalar v = sensor.accel_vrw(a) != Scalar(0) ? sensor.accel_vrw(a) * sdt * N01(gen) : Scalar(0);
                    if (has_rrw) {
                        if (sensor.gyro_rrw(a) != Scalar(0)) {
                            const Scalar step = sensor.gyro_rrw(a) * sdt * N01(gen);
                            g += dt * (bg(a) + step / Scalar(2)) + sensor.gyro_rrw(a) * bridge * N01(gen);
                            bg(a) += step;
                        }
                        if (sensor.accel_rrw(a) != Scalar(0)) {
                            const Scalar step = sensor.accel_rrw(a) * sdt * N01(gen);
                            v += dt * (ba(a) + step / Scalar(2)) + sensor.accel_rrw(a) * bridge * N01(gen);
                            ba(a) += step;
                        }
                    }
                    dth(kk, a) = g;
                    dv(kk, a) = v;
                }
            }
            propagate_increments(traj, opt, dth, dv, [&](std::size_t k, Scalar, const Vector9<Scalar>& x) {
                for (Eigen::Index i = 0; i < nt; ++i)
                    if (idx[static_cast<std::size_t>(i)] == k) out.row(i) += x.transpose();
            });
        }
        if (has_q) {
            for (Eigen::Index i = 0; i < nt; ++i) {
                if (idx[static_cast<std::size_t>(i)] == 0) continue;
                detail::ins_vec3<Scalar> qa, qg;
                for (int a = 0; a < 3; ++a) {
                    qa(a) = sensor.accel_quantization(a) * N01(gen);
                    qg(a) = sensor.gyro_quantization(a) * N01(gen);
                }
                out.row(i).template segment<3>(0) -= (C_out[static_cast<std::size_t>(i)] * qa).transpose();
                out.row(i).template segment<3>(6) += (C_out[static_cast<std::size_t>(i)] * qg).transpose();
            }
        }
        run_out[static_cast<std::size_t>(run)] = std::move(out);
    }
    r.mean = StateHistory<Scalar>::Zero(nt, 9);
    for (const auto& o : run_out) r.mean += o;
    r.mean /= static_cast<Scalar>(n_runs);
    StateHistory<Scalar> ss = StateHistory<Scalar>::Zero(nt, 9);
    for (std::size_t i = 0; i < n_runs; ++i) {
        ss += (run_out[i] - r.mean).cwiseAbs2();
        r.final_states.row(static_cast<Eigen::Index>(i)) = run_out[i].row(nt - 1);
    }
    r.sigma = (ss / static_cast<Scalar>(n_runs - 1)).cwiseSqrt();
    return r;
}

/// @name Double and float aliases
/// @{
using SensorErrorsd = SensorErrors<double>;
using SensorErrorsf = SensorErrors<float>;
using Propagationd = Propagation<double>;
using Propagationf = Propagation<float>;
using PropagationOptionsd = PropagationOptions<double>;
using PropagationOptionsf = PropagationOptions<float>;
using ErrorBudgetd = ErrorBudget<double>;
using ErrorBudgetf = ErrorBudget<float>;
using ErrorAllowanced = ErrorAllowance<double>;
using ErrorAllowancef = ErrorAllowance<float>;
using MonteCarloResultd = MonteCarloResult<double>;
using MonteCarloResultf = MonteCarloResult<float>;
/// @}

}  // namespace allanins
