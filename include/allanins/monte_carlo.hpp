#pragma once
/// @file
/// @brief Monte Carlo of the SINS errors: the response to per-tick sensor error increments (the hook
/// for synthesized noise) and seeded Gaussian runs with the statistical model of the covariance mode.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <random>
#include <type_traits>
#include <vector>

#include <Eigen/Core>

#include "allanins/config.hpp"
#include "allanins/errors.hpp"
#include "allanins/detail/generic_propagation.hpp"
#include "allanins/propagation.hpp"
#include "allanins/sensor_errors.hpp"
#include "allanins/trajectory.hpp"

namespace allanins {

namespace detail {
/// A non-owning reference to an observer(std::size_t k, Scalar t_k, const Vector9<Scalar>& x_k): the
/// propagation of increments is compiled once per Scalar (in liballanins), not once per observer.
template <typename Scalar>
class ins_observer_ref {
public:
    template <typename F, typename = std::enable_if_t<!std::is_same_v<std::decay_t<F>, ins_observer_ref>>>
    ins_observer_ref(F&& f) noexcept  // NOLINT: implicit, as a function reference
        : obj_(const_cast<void*>(static_cast<const void*>(&f))),
          call_([](void* o, std::size_t k, Scalar t, const Vector9<Scalar>& x) {
              (*static_cast<std::remove_reference_t<F>*>(o))(k, t, x);
          }) {}
    void operator()(std::size_t k, Scalar t, const Vector9<Scalar>& x) const { call_(obj_, k, t, x); }

private:
    void* obj_;
    void (*call_)(void*, std::size_t, Scalar, const Vector9<Scalar>&);
};

/// The response to per-tick increments in the model's own body axes and sign (the article's x
/// forward, y up, z starboard, accelerometer increments as the article subtracts them; the
/// local-level model's forward-right-down). Checked by the caller.
/// propagate_increments runs the instance for ins_observer_ref (compiled once, in liballanins); monte_carlo
/// its own, with its observer inlined in the step loop (about 4 % of its time otherwise).
template <typename Scalar, typename Observer>
void ins_increments(const Trajectory<Scalar>& traj, const PropagationOptions<Scalar>& opt,
                    const Eigen::Ref<const Eigen::Matrix<ins_nd<Scalar>, Eigen::Dynamic, 3, Eigen::RowMajor>>& dtheta_b,
                    const Eigen::Ref<const Eigen::Matrix<ins_nd<Scalar>, Eigen::Dynamic, 3, Eigen::RowMajor>>& dv_b,
                    Observer&& observer) {
    const std::size_t n = opt.steps();
    if (opt.model.model == ErrorModel::local_level) {
        generic_increments(local_level_model<Scalar>(ins_navigation(traj), opt.model), opt.dt, n, dtheta_b, dv_b,
                           [&](std::size_t k, Scalar t, const auto& x) {
                               const Vector9<Scalar> y = x.template head<9>();
                               observer(k, t, y);
                           });
        return;
    }
    using V9 = Vector9<Scalar>;
    using V3 = ins_vec3<Scalar>;
    using St = ins_state<Scalar>;
    struct Rhs {
        const Trajectory<Scalar>* traj;
        Scalar t_start;
        bool constant;
        ins_mat3<Scalar> C = ins_mat3<Scalar>::Identity();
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

#define ALLANINS_INCREMENTS_INSTANCES(X, S)                                                                    \
    X void ins_increments<S, ins_observer_ref<S>>(const Trajectory<S>&, const PropagationOptions<S>&,          \
                             const Eigen::Ref<const Eigen::Matrix<S, Eigen::Dynamic, 3, Eigen::RowMajor>>&,    \
                             const Eigen::Ref<const Eigen::Matrix<S, Eigen::Dynamic, 3, Eigen::RowMajor>>&,    \
                             ins_observer_ref<S>&&);
#if !defined(ALLANINS_HEADER_ONLY)
// compiled once, in liballanins (src/propagation_double.cpp, src/propagation_float.cpp)
ALLANINS_INCREMENTS_INSTANCES(extern template, double)
ALLANINS_INCREMENTS_INSTANCES(extern template, float)
#endif
}  // namespace detail

/// @brief Monte Carlo hook: the response of the error model to given per-tick sensor error increments
/// (for example synthesized sensor noise), each held as a constant rate over its tick.
/// @param traj           trajectory.
/// @param opt            time grid; tick i covers [i dt, (i+1) dt].
/// @param dtheta_b       n_steps x 3 gyro angle-increment errors per tick, sensor axes forward-right-down, rad.
/// @param dv_b           n_steps x 3 accelerometer velocity-increment errors per tick, sensor axes
///                       forward-right-down, m/s, physical sign (sensor output = truth + error).
/// @param observer       callable observer(std::size_t k, Scalar t_k, const Vector9<Scalar>& x_k), k = 0..n_steps.
/// The article model takes them in its own axes and sign, as article_frame does the sensor errors:
/// dtheta -> T dtheta, dv -> -T dv (T = article_body_from_frd()).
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
    if (opt.model.model == ErrorModel::local_level) {
        detail::ins_increments<Scalar, detail::ins_observer_ref<Scalar>>(traj, opt, dtheta_b, dv_b, observer);
        return;
    }
    // rows are row vectors: (T v)^T = v^T T^T
    using Rows = Eigen::Matrix<Scalar, Eigen::Dynamic, 3, Eigen::RowMajor>;
    const Eigen::Matrix<Scalar, 3, 3> Tt = article_body_from_frd<Scalar>().transpose();
    const Rows dtheta_a = dtheta_b * Tt;
    const Rows dv_a = -(dv_b * Tt);
    detail::ins_increments<Scalar, detail::ins_observer_ref<Scalar>>(traj, opt, dtheta_a, dv_a, observer);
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
/// @param sensor_frd sensor errors, SI, sensor axes forward-right-down, physical sign.
/// @param times output times, s, each a grid time in [0, t_end] (rounded to the nearest grid time).
/// @throws allanins::invalid_argument for n_runs < 2, or as error_budget.
template <typename Scalar>
MonteCarloResult<Scalar> monte_carlo(const Trajectory<Scalar>& traj, const SensorErrors<Scalar>& sensor_frd,
                                     const PropagationOptions<Scalar>& opt, std::size_t n_runs, std::uint64_t seed,
                                     const Eigen::Ref<const Eigen::Matrix<detail::ins_nd<Scalar>, Eigen::Dynamic, 1>>& times) {
    detail::ins_check_inputs(traj, sensor_frd, opt);
    // the sensor errors in the model's own axes and sign (the article's: article_frame), once; the
    // noise below is drawn and propagated in those axes
    const SensorErrors<Scalar> sensor =
        opt.model.model == ErrorModel::local_level ? sensor_frd : article_frame(sensor_frd);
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
    const bool local = opt.model.model == ErrorModel::local_level;
    // Deterministic responses of the random-constant components at the output times.
    const auto comps = detail::ins_random_constant_components(sensor);
    std::vector<StateHistory<Scalar>> comp_resp(comps.size(), StateHistory<Scalar>::Zero(nt, 9));
    if (!comps.empty()) {
        std::vector<detail::ins_terms<Scalar>> terms;
        for (const auto& c : comps) terms.push_back(detail::ins_make_terms(c, false));
        auto record = [&](std::size_t k, Scalar, const auto& X) {
            for (Eigen::Index i = 0; i < nt; ++i)
                if (idx[static_cast<std::size_t>(i)] == k)
                    for (std::size_t j = 0; j < comps.size(); ++j)
                        comp_resp[j].row(i) = X.col(static_cast<Eigen::Index>(j)).template head<9>().transpose();
        };
        if (local)
            detail::generic_envelope(detail::local_level_model<Scalar>(detail::ins_navigation(traj), opt.model), terms,
                                     opt.dt, n, record);
        else
            detail::ins_envelope_batch_kernel(traj, terms, traj.t_begin(), opt.dt, n, record);
    }
    // Where quantization lands in the reported states: G (Q_a, Q_g) (error_dynamics.hpp).
    std::vector<Eigen::Matrix<Scalar, 9, 6>> G_out(static_cast<std::size_t>(nt));
    for (Eigen::Index i = 0; i < nt; ++i) {
        const Scalar ti = static_cast<Scalar>(idx[static_cast<std::size_t>(i)]) * opt.dt;
        G_out[static_cast<std::size_t>(i)] =
            local ? Eigen::Matrix<Scalar, 9, 6>(detail::local_level_model<Scalar>(detail::ins_navigation(traj), opt.model)
                                                    .at(ti).G.template topRows<9>())
                  : Eigen::Matrix<Scalar, 9, 6>(detail::article_model<Scalar>(traj).at(ti).G);
    }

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
            detail::ins_increments(traj, opt, dth, dv, [&](std::size_t k, Scalar, const Vector9<Scalar>& x) {
                for (Eigen::Index i = 0; i < nt; ++i)
                    if (idx[static_cast<std::size_t>(i)] == k) out.row(i) += x.transpose();
            });
        }
        if (has_q) {
            for (Eigen::Index i = 0; i < nt; ++i) {
                if (idx[static_cast<std::size_t>(i)] == 0) continue;
                Eigen::Matrix<Scalar, 6, 1> q;
                for (int a = 0; a < 3; ++a) {
                    q(a) = sensor.accel_quantization(a) * N01(gen);
                    q(3 + a) = sensor.gyro_quantization(a) * N01(gen);
                }
                out.row(i) += (G_out[static_cast<std::size_t>(i)] * q).transpose();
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
using MonteCarloResultd = MonteCarloResult<double>;
using MonteCarloResultf = MonteCarloResult<float>;
/// @}

/// The instances compiled into liballanins, for double and float (src/error_model_double.cpp,
/// src/error_model_float.cpp).
#define ALLANINS_MONTE_CARLO_INSTANCES(X, S)                                                                   \
    X MonteCarloResult<S> monte_carlo<S>(const Trajectory<S>&, const SensorErrors<S>&,                          \
                                         const PropagationOptions<S>&, std::size_t, std::uint64_t,               \
                                         const Eigen::Ref<const Eigen::Matrix<S, Eigen::Dynamic, 1>>&);
#if !defined(ALLANINS_HEADER_ONLY)
ALLANINS_MONTE_CARLO_INSTANCES(extern template, double)
ALLANINS_MONTE_CARLO_INSTANCES(extern template, float)
#endif

}  // namespace allanins
