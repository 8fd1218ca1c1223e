#pragma once
/// @file
/// @brief Propagation of the SINS error states along a trajectory (docs/model.md sections 3-5): the
/// article's deterministic envelope and the covariance (the true 1-sigma of the same linear model
/// driven by white noise). The model is the one of error_dynamics.hpp.
///
/// Design note.
/// - The singular forcing n / (2 sqrt(t)): the envelope is integrated in the variable u = sqrt(t)
///   (dt = 2 u du), which turns n / (2 sqrt(t)) dt into n du, so the right-hand side is smooth in u:
///       dx/du = 2 u (F(t) x + G(t) e(t)) + G(t) n.
///   Classic RK4 (rk4.hpp) steps from u_k = sqrt(t_k) to u_{k+1} on the requested time grid, each step
///   split so that no sub-step in u exceeds dt / 2 (only the first second is split), so the solution
///   converges at 4th order in dt from t = 0 (detail/sqrt_time.hpp).
/// - Covariance mode: white VRW / ARW of PSD n^2 and rate random walks (six extra states, only when
///   K != 0) propagate through the Lyapunov equation P' = F P + P F^T + G Qc G^T by RK4 in t
///   (smooth: P grows like t); every other source is a random constant of 1-sigma equal to its given
///   value, independent per sensor axis (bias instability is treated as a random constant over the run),
///   whose response is the deterministic response; quantization adds G diag(Q^2) G^T.
/// - The article model runs on hand-tuned kernels (detail/article_kernels.hpp), every other model on
///   the generic propagation of its state space (detail/generic_propagation.hpp); the kernels are
///   tested against the generic propagation of article_dynamics.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <type_traits>
#include <vector>

#include <Eigen/Core>

#include "allanins/config.hpp"
#include "allanins/detail/article_kernels.hpp"
#include "allanins/detail/generic_propagation.hpp"
#include "allanins/error_dynamics.hpp"
#include "allanins/errors.hpp"
#include "allanins/navigation.hpp"
#include "allanins/propagator.hpp"
#include "allanins/sensor_errors.hpp"
#include "allanins/trajectory.hpp"

namespace allanins {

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
    ModelOptions<Scalar> model;    ///< the error model (article by default) and its options.
    /// First-order Gauss-Markov biases (SI, sensor axes forward-right-down; none by default). Covariance mode only: the
    /// states are augmented by them as in ErrorPropagator (stationary start, P0 = sigma^2); envelope
    /// mode refuses them (a zero-mean process has no signed response to add to the envelope).
    GaussMarkovBiases<Scalar> gauss_markov;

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
    ErrorModel model = ErrorModel::article;  ///< the model; its frame names the axes (model_frame_axes)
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
    opt.model.validate();
    opt.gauss_markov.validate();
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
            ins_lyapunov_rrw_kernel(traj, vrw2, arw2, ka2, kg2, t_start, opt.dt, n, obs);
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

/// The local-level model on a NavigationTrajectory, as a model provider (ten states).
template <typename Scalar>
class local_level_model {
public:
    static constexpr int N = 10;
    local_level_model(const NavigationTrajectory<Scalar>& traj, const ModelOptions<Scalar>& o)
        : traj_(&traj), o_(o), t_start_(traj.t_begin()), constant_(traj.inputs_constant()) {
        if (constant_) ss0_ = local_level_dynamics(traj.nav_sample(t_start_), o_);
    }
    ErrorStateSpace<Scalar, 10> at(Scalar t) const {
        return constant_ ? ss0_ : local_level_dynamics(traj_->nav_sample(t_start_ + t), o_);
    }
    bool constant() const { return constant_; }

private:
    const NavigationTrajectory<Scalar>* traj_;
    ModelOptions<Scalar> o_;
    Scalar t_start_;
    bool constant_;
    ErrorStateSpace<Scalar, 10> ss0_;
};

/// The trajectory as a NavigationTrajectory, which the local-level model needs.
template <typename Scalar>
const NavigationTrajectory<Scalar>& ins_navigation(const Trajectory<Scalar>& traj) {
    const auto* nav = dynamic_cast<const NavigationTrajectory<Scalar>*>(&traj);
    ALLANINS_CHECK(nav != nullptr,
                   "propagate: model local_level needs a NavigationTrajectory (latitude, altitude and NED velocity), "
                   "got another kind of trajectory");
    return *nav;
}

/// Envelope of any model, recorded.
template <typename Scalar>
void ins_envelope_any(const Trajectory<Scalar>& traj, const SensorErrors<Scalar>& sensor,
                      const PropagationOptions<Scalar>& opt, Propagation<Scalar>& p);
/// Covariance of any model, recorded.
template <typename Scalar>
void ins_covariance_any(const Trajectory<Scalar>& traj, const SensorErrors<Scalar>& sensor,
                        const PropagationOptions<Scalar>& opt, Propagation<Scalar>& p);

/// The generic envelope (any model provider, through model_ref) recorded into p.
template <typename Scalar>
void generic_envelope_record(const model_ref<ins_nd<Scalar>>& model, const SensorErrors<Scalar>& s,
                             const PropagationOptions<Scalar>& opt, Propagation<Scalar>& p);
/// The generic covariance run (any model provider, through model_ref) recorded into p.
template <typename Scalar>
void generic_covariance_record(const model_ref<ins_nd<Scalar>>& model, const SensorErrors<Scalar>& s,
                               const PropagationOptions<Scalar>& opt, Propagation<Scalar>& p);

/// The instances compiled into liballanins (src/propagation_double.cpp, src/propagation_float.cpp):
/// the article kernels and the generic propagation of every model, for double and float.
#define ALLANINS_PROPAGATION_INSTANCES(X, S)                                                              \
    X void generic_envelope_record<S>(const model_ref<S>&, const SensorErrors<S>&, const PropagationOptions<S>&, \
                                      Propagation<S>&);                                                   \
    X void generic_covariance_record<S>(const model_ref<S>&, const SensorErrors<S>&,                       \
                                        const PropagationOptions<S>&, Propagation<S>&);                   \
    X void ins_envelope_any<S>(const Trajectory<S>&, const SensorErrors<S>&, const PropagationOptions<S>&, \
                               Propagation<S>&);                                                          \
    X void ins_covariance_any<S>(const Trajectory<S>&, const SensorErrors<S>&, const PropagationOptions<S>&, \
                                 Propagation<S>&);
#if !defined(ALLANINS_HEADER_ONLY)
// (declared here, before any use, so that no translation unit instantiates them implicitly)
ALLANINS_PROPAGATION_INSTANCES(extern template, double)
ALLANINS_PROPAGATION_INSTANCES(extern template, float)
#endif

template <typename Scalar>
void generic_envelope_record(const model_ref<ins_nd<Scalar>>& model, const SensorErrors<Scalar>& s,
                             const PropagationOptions<Scalar>& opt, Propagation<Scalar>& p) {
    const std::size_t n = opt.steps();
    ins_prepare(p, PropagationMode::envelope, n, opt.output_stride);
    Eigen::Index row = 0;
    ins_stride wants{opt.output_stride, n};
    const std::vector<ins_terms<Scalar>> terms{ins_make_terms(s, true)};
    generic_envelope(model, terms, opt.dt, n, [&](std::size_t k, Scalar t, const auto& X) {
        if (!wants(k)) return;
        p.t(row) = t;
        p.x.row(row) = X.col(0).template head<9>().transpose();
        ++row;
    });
    const Vector9<Scalar> last = p.x.row(p.x.rows() - 1).transpose();
    p.P_end = last * last.transpose();
}

/// The generic covariance run (any model provider): Lyapunov for white noise and rate random walks,
/// the random constants' responses, quantization; recorded into p. For time-invariant dynamics (a
/// vehicle at rest) both parts advance by their exact transition over each output interval
/// (Van Loan), which equals the limit of the RK4 steps and costs one update per stored row.
template <typename Scalar>
void generic_covariance_record(const model_ref<ins_nd<Scalar>>& model, const SensorErrors<Scalar>& s,
                               const PropagationOptions<Scalar>& opt, Propagation<Scalar>& p) {
    const std::size_t n = opt.steps();
    const std::size_t stride = opt.output_stride;
    ins_prepare(p, PropagationMode::covariance, n, stride);
    StateHistory<Scalar>& var = p.x;
    var.setZero();
    Matrix9<Scalar> P_end = Matrix9<Scalar>::Zero();
    {
        Eigen::Index row = 0;
        ins_stride wants{stride, n};
        const auto qw = sensor_white_noise_psd(s), qr = sensor_rate_random_walk_psd(s);
        if (!qw.isZero(Scalar(0)) || !qr.isZero(Scalar(0))) {
            generic_lyapunov(
                model, qw, qr, opt.dt, n,
                [&](std::size_t k, Scalar t, const auto& P) {
                    if (!wants(k)) return;
                    p.t(row) = t;
                    var.row(row) += P.diagonal().template head<9>().transpose();
                    if (k == n) P_end += P.template topLeftCorner<9, 9>();
                    ++row;
                },
                stride);
        } else {
            for (std::size_t k = 0; k <= n; ++k)
                if (wants(k)) p.t(row++) = static_cast<Scalar>(k) * opt.dt;
        }
    }
    const auto comps = ins_random_constant_components(s);
    if (!comps.empty()) {
        std::vector<ins_terms<Scalar>> terms;
        for (const auto& c : comps) terms.push_back(ins_make_terms(c, false));
        Eigen::Index row = 0;
        ins_stride wants{stride, n};
        auto record = [&](std::size_t k, Scalar, const auto& X) {
            if (!wants(k)) return;
            const auto X9 = X.template topRows<9>();
            var.row(row) += X9.cwiseAbs2().rowwise().sum().transpose();
            if (k == n) P_end += X9 * X9.transpose();
            ++row;
        };
        if (model.constant())
            generic_constant_response(model, terms, opt.dt, n, stride, record);
        else
            generic_envelope(model, terms, opt.dt, n, record);
    }
    if (!s.accel_quantization.isZero(Scalar(0)) || !s.gyro_quantization.isZero(Scalar(0))) {
        Eigen::Matrix<Scalar, 6, 1> q2;
        q2 << s.accel_quantization.cwiseAbs2(), s.gyro_quantization.cwiseAbs2();
        for (Eigen::Index row = 0; row < p.t.size(); ++row) {
            if (p.t(row) <= Scalar(0)) continue;
            const auto ss = model.at(p.t(row));
            const Matrix9<Scalar> PQ = (ss.G * q2.asDiagonal() * ss.G.transpose()).template topLeftCorner<9, 9>();
            var.row(row) += PQ.diagonal().transpose();
            if (row == p.t.size() - 1) P_end += PQ;
        }
    }
    var = var.cwiseMax(Scalar(0)).cwiseSqrt();
    p.P_end = P_end;
}

/// Refuses a result that stopped being finite (the inputs were checked, so this is an overflow of the
/// model itself, e.g. the free vertical channel, which grows like exp(t sqrt(2 g / R)), over a very
/// long span), naming the first stored time where it happened.
template <typename Scalar>
void ins_check_finite(const Propagation<Scalar>& p) {
    if (p.x.allFinite() && p.P_end.allFinite()) return;
    Eigen::Index row = 0;
    while (row < p.x.rows() && p.x.row(row).allFinite()) ++row;
    const Scalar t_bad = row < p.t.size() ? p.t(row) : p.t(p.t.size() - 1);
    const Scalar t_ok = row > 0 ? p.t(row - 1) : Scalar(0);
    detail::throw_invalid("propagate: the error states overflowed (stopped being finite) at t = ", t_bad,
                          " s (finite up to ", t_ok, " s) with the ", p.model == ErrorModel::local_level ? "local_level" : "article",
                          " model; shorten t_end or bound the growth (e.g. the local-level vertical channel baro or "
                          "held instead of free)");
}

/// Adds the covariance of the Gauss-Markov biases of opt (independent of every other source) to a
/// covariance run p. Time-invariant dynamics: exact over each output interval (Van Loan, any dt / T).
/// Otherwise: the step-wise propagator (exact Gauss-Markov steps when dt > T / 4, RK4 elsewhere) with
/// the sample at mid-step held over each step, so the result is the ErrorPropagator's.
template <typename Scalar>
void ins_add_gauss_markov(const Trajectory<Scalar>& traj, const PropagationOptions<Scalar>& opt,
                          Propagation<Scalar>& p) {
    const GaussMarkovBiases<Scalar>& gm = opt.gauss_markov;
    if (gm.none()) return;
    const std::size_t n = opt.steps(), stride = opt.output_stride;
    StateHistory<Scalar> var = p.x.cwiseAbs2();
    Matrix9<Scalar> P_end = p.P_end;
    Eigen::Index row = 0;
    ins_stride wants{stride, n};
    auto obs = [&](std::size_t k, Scalar, const auto& P) {
        if (!wants(k)) return;
        var.row(row) += P.diagonal().template head<9>().transpose();
        if (k == n) P_end += P.template topLeftCorner<9, 9>();
        ++row;
    };
    const bool local = opt.model.model == ErrorModel::local_level;
    if (traj.inputs_constant()) {
        if (local)
            generic_gauss_markov_constant(local_level_model<Scalar>(ins_navigation(traj), opt.model), gm, opt.dt, n,
                                          stride, obs);
        else
            generic_gauss_markov_constant(article_model<Scalar>(traj), article_frame(gm), opt.dt, n, stride, obs);
    } else {
        ErrorPropagator<Scalar> prop(SensorErrors<Scalar>{}, opt.model, gm);  // converts for the article itself
        const NavigationTrajectory<Scalar>* nav = local ? &ins_navigation(traj) : nullptr;
        const Scalar t0 = traj.t_begin();
        obs(std::size_t(0), Scalar(0), prop.augmented_covariance());
        for (std::size_t k = 0; k < n; ++k) {
            const Scalar tm = t0 + (static_cast<Scalar>(k) + Scalar(0.5)) * opt.dt;
            if (local)
                prop.step(opt.dt, nav->nav_sample(tm));
            else
                prop.step(opt.dt, traj.sample(tm), traj.gravity_g());
            obs(k + 1, prop.time(), prop.augmented_covariance());
        }
    }
    ALLANINS_ASSERT(row == p.t.size());
    p.x = var.cwiseMax(Scalar(0)).cwiseSqrt();
    p.P_end = P_end;
}

template <typename Scalar>
void ins_envelope_any(const Trajectory<Scalar>& traj, const SensorErrors<Scalar>& sensor,
                      const PropagationOptions<Scalar>& opt, Propagation<Scalar>& p) {
    ALLANINS_CHECK(opt.gauss_markov.none(),
                   "propagate: Gauss-Markov biases (PropagationOptions::gauss_markov) are modelled in covariance mode "
                   "only; the envelope has no signed response for a zero-mean process. Use PropagationMode::covariance");
    if (opt.model.model == ErrorModel::local_level)
        generic_envelope_record(local_level_model<Scalar>(ins_navigation(traj), opt.model), sensor, opt, p);
    else  // the article's kernels take its own body axes and sign
        ins_envelope_record(traj, ins_make_terms(article_frame(sensor), true), opt, p);
    p.model = opt.model.model;
    ins_check_finite(p);
}

template <typename Scalar>
void ins_covariance_any(const Trajectory<Scalar>& traj, const SensorErrors<Scalar>& sensor,
                        const PropagationOptions<Scalar>& opt, Propagation<Scalar>& p) {
    if (opt.model.model == ErrorModel::local_level)
        generic_covariance_record(local_level_model<Scalar>(ins_navigation(traj), opt.model), sensor, opt, p);
    else  // the article's kernels take its own body axes and sign
        ins_covariance_record(traj, article_frame(sensor), opt, p);
    ins_add_gauss_markov(traj, opt, p);
    p.model = opt.model.model;
    ins_check_finite(p);
}

}  // namespace detail

/// @brief The article's deterministic model (docs/model.md section 3): every source's response added with
/// its sign, random walks replaced by their 1-sigma envelope n sqrt(t) (VRW/ARW) and (2/3) K t^(3/2)
/// (RRW), quantization as a constant offset Q.
/// @param traj   the trajectory (sampled at traj.t_begin() + t, t since start).
/// @param sensor sensor errors, SI, sensor axes forward-right-down, physical sign (the article model
///               converts them to its own axes and sign, article_frame).
/// @param opt    time grid (t_end, dt, output stride).
/// @return the signed states at t = 0, dt, ..., t_end (every output_stride-th step and the last).
/// @throws allanins::invalid_argument for invalid sensor errors or grid, or a grid beyond the trajectory.
template <typename Scalar>
Propagation<Scalar> propagate_envelope(const Trajectory<Scalar>& traj, const SensorErrors<Scalar>& sensor,
                                       const PropagationOptions<Scalar>& opt = {}) {
    detail::ins_check_inputs(traj, sensor, opt);
    Propagation<Scalar> p;
    detail::ins_envelope_any(traj, sensor, opt, p);
    return p;
}

/// @brief As propagate_envelope, writing into `out` and reusing its storage when the grid size is
/// unchanged (no allocation in repeated runs, e.g. parameter sweeps).
template <typename Scalar>
void propagate_envelope_into(Propagation<Scalar>& out, const Trajectory<Scalar>& traj,
                             const SensorErrors<Scalar>& sensor, const PropagationOptions<Scalar>& opt = {}) {
    detail::ins_check_inputs(traj, sensor, opt);
    detail::ins_envelope_any(traj, sensor, opt, out);
}

/// @brief Covariance propagation (docs/model.md section 5): the 1-sigma of each state when VRW, ARW and the
/// rate random walks are white / integrated white noise, the systematic sources random constants of
/// 1-sigma equal to their values (independent per sensor axis), quantization a white output error
/// of 1-sigma Q, and opt.gauss_markov first-order Gauss-Markov biases (augmented states, stationary
/// start; exact for any dt / T).
/// @return 1-sigma histories in x, the full covariance at t_end in P_end.
/// @throws allanins::invalid_argument as propagate_envelope.
template <typename Scalar>
Propagation<Scalar> propagate_covariance(const Trajectory<Scalar>& traj, const SensorErrors<Scalar>& sensor,
                                         const PropagationOptions<Scalar>& opt = {}) {
    detail::ins_check_inputs(traj, sensor, opt);
    Propagation<Scalar> p;
    detail::ins_covariance_any(traj, sensor, opt, p);
    return p;
}

/// @brief As propagate_covariance, writing into `out` and reusing its storage when the grid size is
/// unchanged.
template <typename Scalar>
void propagate_covariance_into(Propagation<Scalar>& out, const Trajectory<Scalar>& traj,
                               const SensorErrors<Scalar>& sensor, const PropagationOptions<Scalar>& opt = {}) {
    detail::ins_check_inputs(traj, sensor, opt);
    detail::ins_covariance_any(traj, sensor, opt, out);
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

/// @name Double and float aliases
/// @{
using Propagationd = Propagation<double>;
using Propagationf = Propagation<float>;
using PropagationOptionsd = PropagationOptions<double>;
using PropagationOptionsf = PropagationOptions<float>;
/// @}

/// The entry points compiled into liballanins, for double and float (src/propagation_*.cpp).
#define ALLANINS_PROPAGATE_INSTANCES(X, S)                                                                  \
    X struct Propagation<S>;                                                                                \
    X Propagation<S> propagate_envelope<S>(const Trajectory<S>&, const SensorErrors<S>&,                     \
                                           const PropagationOptions<S>&);                                   \
    X void propagate_envelope_into<S>(Propagation<S>&, const Trajectory<S>&, const SensorErrors<S>&,          \
                                      const PropagationOptions<S>&);                                        \
    X Propagation<S> propagate_covariance<S>(const Trajectory<S>&, const SensorErrors<S>&,                   \
                                             const PropagationOptions<S>&);                                 \
    X void propagate_covariance_into<S>(Propagation<S>&, const Trajectory<S>&, const SensorErrors<S>&,        \
                                        const PropagationOptions<S>&);                                      \
    X Propagation<S> propagate<S>(const Trajectory<S>&, const SensorErrors<S>&, const PropagationOptions<S>&, \
                                  PropagationMode);
#if !defined(ALLANINS_HEADER_ONLY)
ALLANINS_PROPAGATE_INSTANCES(extern template, double)
ALLANINS_PROPAGATE_INSTANCES(extern template, float)
#endif

}  // namespace allanins
