#pragma once
/// @file
/// @brief A step-wise error propagator for simulation loops: `step(dt, sample)` advances the mean and
/// the covariance of the error states by one step along a trajectory that the caller owns, with read
/// access to both. It is built on the same state space (error_dynamics.hpp) as the batch propagation.
///
/// Design note.
/// - State. The navigation error states of the model (9 article, 10 local-level) augmented by the
///   sensor-error states that the given SensorErrors need (covariance augmentation):
///     accel_bias, gyro_bias (3 + 3): b + B, random constants of 1-sigma sqrt(b^2 + B^2) per axis,
///       driven by the rate random walk K (PSD K^2) when K != 0;
///     accel_gauss_markov, gyro_gauss_markov (3 + 3): first-order Gauss-Markov biases,
///       b' = -b / T + w, stationary 1-sigma sigma (PSD of w: 2 sigma^2 / T);
///     accel_trend, gyro_trend (3 + 3): rate ramps R, random constants entering as R t;
///     accel_scale_factor, gyro_scale_factor (9 + 9): the full 3x3 matrices dK + M_a and dC + M_g,
///       random constants acting on the whole specific force f_b (or a_b, as chosen) and on the rate
///       the gyros sense.
///   Only blocks with a non-zero value are present (state_names() lists them).
/// - Mean: the signed response of the systematic errors (the augmented state starts at their given
///   values, zero-mean noise adds nothing). Covariance: P0 = diag(value^2) over the sensor states
///   (b and B, dK and M independent; each entry of a scale-factor matrix its own random constant,
///   whereas propagate_covariance takes each sensor's row as one), Lyapunov P' = F P + P F^T + G Qc G^T with the
///   white VRW / ARW (PSD n^2), the rate random walks and the Gauss-Markov drivers.
/// - Each step is the discrete transition of the model with the sample held over it: pass the sample
///   at mid-step for second-order accuracy in a time-varying trajectory (exact for a constant one).
///   x <- Phi x, P <- Phi P Phi^T + Qd, by blocks (the sensor states' own dynamics are diagonal:
///   random constants and Gauss-Markov states), with Phi from the Taylor series of the navigation
///   block and closed forms for the sensor columns, Qd by Simpson's rule on the smooth responses and in
///   closed form for the exponential ones (discretize_into): exact in the Gauss-Markov part for any
///   dt / T. discretize() returns {Phi, Qd} for a filter of one's own.
/// - Simulator use: every matrix of a step is sized at construction (detail/propagator_workspace.hpp),
///   so step(), try_step() and updates of up to 6 rows allocate nothing; try_step() / try_update()
///   return a StepStatus instead of throwing (errors.hpp: builds without exceptions); time() is
///   t0 + k dt, not a running sum.
/// - Measurement updates (update(H, R), aided.hpp for the usual aiding sensors): Joseph form.
/// - Quantization is an output error, added to covariance() (not to the state).

#include <cmath>
#include <cstddef>
#include <limits>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/LU>

#include "allanins/config.hpp"
#include "allanins/detail/propagator_workspace.hpp"
#include "allanins/error_dynamics.hpp"
#include "allanins/errors.hpp"
#include "allanins/navigation.hpp"
#include "allanins/rk4.hpp"
#include "allanins/sensor_errors.hpp"
#include "allanins/trajectory.hpp"

namespace allanins {

/// @brief What a non-throwing step or update of ErrorPropagator found (ok: it was applied).
enum class StepStatus {
    ok,                     ///< applied
    invalid_dt,             ///< dt not finite or not > 0 s
    non_finite_sample,      ///< a sample value not finite, or |lat| >= 89.9 deg
    wrong_sample,           ///< a TrajectorySample to a local-level propagator, or a NavigationSample to an article one
    resonance,              ///< a Gauss-Markov correlation time resonates with the navigation dynamics
    bad_measurement,        ///< H, R of the wrong shape or not finite
    not_positive_definite,  ///< H P H^T + R not positive definite
};

/// @brief A sentence for a StepStatus.
inline const char* status_message(StepStatus s) {
    switch (s) {
        case StepStatus::ok: return "ok";
        case StepStatus::invalid_dt: return "dt must be finite and > 0 s";
        case StepStatus::non_finite_sample: return "the sample must be finite with |lat| < 89.9 deg";
        case StepStatus::wrong_sample:
            return "the sample does not fit the model: a NavigationSample for local_level, a TrajectorySample for article";
        case StepStatus::resonance: return "a Gauss-Markov correlation time resonates with the navigation dynamics; change dt or T";
        case StepStatus::bad_measurement: return "H must be r x (number of states) and R r x r, both finite";
        case StepStatus::not_positive_definite: return "H P H^T + R is not positive definite";
    }
    return "unknown status";
}

/// @brief The step-wise propagator (see the file note).
template <typename Scalar_>
class ErrorPropagator {
    static_assert(std::is_floating_point_v<Scalar_>, "ErrorPropagator: Scalar must be floating point");

public:
    using Scalar = Scalar_;
    using VectorX = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
    using MatrixX = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
    using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
    /// @brief The discrete transition and noise of one step over the augmented state (discretize()).
    struct Discretization {
        MatrixX Phi;  ///< transition, n x n
        MatrixX Qd;   ///< noise covariance, n x n
    };

    /// @param sensor sensor errors (SI, sensor axes forward-right-down, physical sign).
    /// @param model  the error model (article or local_level) and its options.
    /// @param gm     Gauss-Markov biases (default none; sensor axes forward-right-down).
    /// With the article model the propagator converts both once (article_frame) to the article's body
    /// axes and sign, so its sensor-error states (augmented_state() after the navigation states) are
    /// those of article_frame(sensor): x forward, y up, z starboard, the accelerometer ones negated.
    /// @throws allanins::invalid_argument for invalid sensor errors, options or Gauss-Markov biases.
    explicit ErrorPropagator(const SensorErrors<Scalar>& sensor, const ModelOptions<Scalar>& model = {},
                             const GaussMarkovBiases<Scalar>& gm = {});

    /// @brief One step of dt (s) of the article model with the sample held over the step.
    /// @param gravity_g gravity in the article's geographic frame, m/s^2 (default (0, -9.80665, 0)).
    /// @throws allanins::invalid_argument for dt <= 0, a non-finite sample, or a local-level propagator.
    void step(Scalar dt, const TrajectorySample<Scalar>& sample,
              const Vector3& gravity_g = Vector3(Scalar(0), Scalar(-standard_gravity), Scalar(0))) {
        raise_on(try_step(dt, sample, gravity_g), dt);
    }
    /// @brief One step of dt (s) of the local-level model with the sample held over the step.
    /// @throws allanins::invalid_argument for dt <= 0, a non-finite sample, or an article propagator.
    void step(Scalar dt, const NavigationSample<Scalar>& sample) { raise_on(try_step(dt, sample), dt); }

    /// @brief step() without throwing: returns what was wrong (the propagator is then unchanged).
    StepStatus try_step(Scalar dt, const TrajectorySample<Scalar>& sample,
                        const Vector3& gravity_g = Vector3(Scalar(0), Scalar(-standard_gravity), Scalar(0))) noexcept;
    /// @brief step() without throwing: returns what was wrong (the propagator is then unchanged).
    StepStatus try_step(Scalar dt, const NavigationSample<Scalar>& sample) noexcept;

    /// @brief The discrete transition and noise of the augmented state over a step of dt (s) from the
    /// current time with the sample held: x_{k+1} = Phi x_k, P_{k+1} = Phi P_k Phi^T + Qd (what step()
    /// applies), for a filter of one's own. Allocates the two matrices it returns.
    /// @throws allanins::invalid_argument as step().
    Discretization discretize(Scalar dt, const NavigationSample<Scalar>& sample) const;
    /// @brief discretize() of the article model.
    Discretization discretize(Scalar dt, const TrajectorySample<Scalar>& sample,
                              const Vector3& gravity_g = Vector3(Scalar(0), Scalar(-standard_gravity), Scalar(0))) const;

    /// @brief A measurement update of the covariance (and of the mean error) for z = H x + v, v of
    /// covariance R: the gain K = P H^T (H P H^T + R)^-1, the Joseph form P <- (I - K H) P (I - K H)^T
    /// + K R K^T (symmetric and positive semi-definite for any K), the mean x <- (I - K H) x. H is r x
    /// augmented_state().size(); up to 6 rows it allocates nothing.
    /// @throws allanins::invalid_argument for wrong shapes, non-finite values, or H P H^T + R not
    /// positive definite.
    void update(const Eigen::Ref<const MatrixX>& H, const Eigen::Ref<const MatrixX>& R) {
        const StepStatus st = try_update(H, R);
        ALLANINS_CHECK(st == StepStatus::ok, "ErrorPropagator::update: ", status_message(st), " (H is ", H.rows(), " x ",
                       H.cols(), ", R ", R.rows(), " x ", R.cols(), ", ", n_, " states)");
    }
    /// @brief update() without throwing (the propagator is unchanged unless it returns ok).
    StepStatus try_update(const Eigen::Ref<const MatrixX>& H, const Eigen::Ref<const MatrixX>& R) noexcept;

    /// @brief The gain K of the last successful update (n x r).
    Eigen::Block<const MatrixX> last_gain() const { return Eigen::Block<const MatrixX>(w_.K, 0, 0, n_, r_last_); }
    /// @brief The update with a given gain K (n x r), e.g. another filter's: Joseph form with H (r x n)
    /// and R (r x r) as in update(); the covariance of the error of a filter that applies K.
    StepStatus try_apply_gain(const Eigen::Ref<const MatrixX>& K, const Eigen::Ref<const MatrixX>& H,
                              const Eigen::Ref<const MatrixX>& R) noexcept;
    /// @brief Sets the covariance of the navigation states (N x N: an initial uncertainty); their
    /// correlations with the sensor states are reset to zero.
    /// @throws allanins::invalid_argument for a wrong shape or a non-finite, non-symmetric matrix.
    void set_navigation_covariance(const Eigen::Ref<const MatrixX>& P0);

    /// @brief Time since the start, s: t0 + k dt, with k the steps since dt last changed and t0 the time then.
    Scalar time() const { return t0_ + static_cast<Scalar>(k_run_) * dt_run_; }
    /// @brief Number of steps taken.
    std::size_t steps() const { return k_; }
    /// @brief The mean of the nine navigation error states (the signed response of the systematic errors).
    Vector9<Scalar> state() const { return x_.template head<9>(); }
    /// @brief The covariance of the nine navigation error states, quantization included.
    Matrix9<Scalar> covariance() const;
    /// @brief The 1-sigma of the nine navigation error states (square root of covariance()'s diagonal).
    Vector9<Scalar> sigma() const { return covariance().diagonal().cwiseMax(Scalar(0)).cwiseSqrt(); }
    /// @brief The whole augmented state (navigation states, then the blocks of state_names()).
    const VectorX& augmented_state() const { return x_; }
    /// @brief The whole augmented covariance (without quantization).
    const MatrixX& augmented_covariance() const { return P_; }
    /// @brief The sensor-state blocks present, in order after the navigation states.
    const std::vector<std::string>& state_names() const { return names_; }
    /// @brief Index of the first state of each block of state_names().
    const std::vector<int>& state_offsets() const { return offsets_; }
    /// @brief Number of navigation states (9 article, 10 local-level: the tenth is the baro loop's).
    int navigation_states() const { return n_nav_; }

private:
    /// Most noise columns of a step: the six white noises, six rate random walks, six Gauss-Markov drivers.
    static constexpr int max_noise_columns = 18;

    /// The state space of either model (9 or 10 navigation states) in storage of fixed capacity, so that
    /// the step and its discretisation are compiled once per Scalar, not once per model (the values are
    /// those of the model's ErrorStateSpace, copied).
    struct NavStateSpace {
        detail::nav_matrix<Scalar> F;
        Eigen::Matrix<Scalar, Eigen::Dynamic, 6, 0, 10, 6> G;
        Vector3 f_b, a_b, omega_b;
        template <int N>
        explicit NavStateSpace(const ErrorStateSpace<Scalar, N>& ss)
            : F(ss.F), G(ss.G), f_b(ss.f_b), a_b(ss.a_b), omega_b(ss.omega_b) {}
    };

    static bool navigation_sample_ok(const NavigationSample<Scalar>& s) {
        return std::isfinite(s.lat) && std::abs(s.lat) < Scalar(1.5690) && std::isfinite(s.alt) && s.v_n.allFinite() &&
               s.C_nb.allFinite() && s.f_b.allFinite() && s.omega_ib_b.allFinite();
    }

    void raise_on(StepStatus st, Scalar dt) const {
        if (st == StepStatus::ok) return;
        if (st == StepStatus::invalid_dt)
            detail::throw_invalid("ErrorPropagator::step: dt must be finite and > 0 s, got ", dt);
        if (st == StepStatus::resonance)
            detail::throw_invalid("ErrorPropagator::step: Gauss-Markov correlation time ", resonant_tau_,
                                  " s resonates with the navigation dynamics (F + I / T singular); change dt or T");
        detail::throw_invalid("ErrorPropagator::step: ", status_message(st));
    }

    Discretization discretization(Scalar dt, const NavStateSpace& ss) const;

    /// The step: discretise (discretize_into), then x <- Phi x and P <- Phi P Phi^T + Qd by blocks,
    /// with the sensor block of Phi diagonal (see detail/propagator_workspace.hpp):
    ///     X = Phi_nn P_ns + Gamma P_ss,   Y = Phi_nn P_nn + Gamma P_ns^T,
    ///     P_nn <- Y Phi_nn^T + X Gamma^T + Qd_nn,  P_ns <- X diag(e) + Qd_ns,  P_ss <- e e^T .* P_ss + diag(qd_s)
    /// (2 N^3 + 3 N^2 m + N m^2 multiplications instead of the 2 (N + m)^3 of a dense product).
    StepStatus advance(Scalar dt, const NavStateSpace& ss) noexcept;

    /// The discrete transition and noise of one step of h from time t0 (the trends' coupling is t G),
    /// into w. With A the navigation block of F and b_j the column through which sensor state j drives
    /// the navigation states:
    ///  - Phi_nn = exp(A h), Psi1 = int_0^h exp(A u) du, Psi2 = int_0^h exp(A (h - s)) s ds, from the
    ///    Taylor series over h / 2, stopped where a term is below rounding relative to the sum, and one
    ///    doubling;
    ///  - random constants (biases, scale factors): Gamma_j = Psi1 b_j; trends: (t0 Psi1 + Psi2) b_j;
    ///  - Gauss-Markov states of rate lam: Gamma_j = e^{-lam h} sum_k ((A + lam I) h)^k h b_j / (k + 1)!,
    ///    and where lam h > stiff_ratio the closed form (A + lam I)^-1 (Phi_nn - e^{-lam h} I) b_j;
    ///  - Qd = int_0^h Phi(u) L L^T Phi(u)^T du (L the noise inputs) by Simpson's rule on the smooth
    ///    responses, except the sensor block, exact (K^2 h; sigma^2 (1 - e^{-2 lam h})), and the
    ///    exponential part of a stiff Gauss-Markov state's response l(u) = e^{-lam u} a - s(u), a =
    ///    sqrt(q) (k; e_j), k = -(A + lam I)^-1 b_j, s(u) = sqrt(q) (e^{A u} k; 0), integrated in closed form:
    ///    int l l^T = c2 a a^T - a c^T - c a^T + int s s^T, c2 = (1 - e^{-2 lam h}) / (2 lam),
    ///    c = sqrt(q) ((A - lam I)^-1 (e^{-lam h} Phi_nn - I) k; 0).
    /// Returns resonance (tau: the correlation time) when A + lam I or A - lam I is singular.
    StepStatus discretize_into(detail::propagator_workspace<Scalar>& w, Scalar h, const NavStateSpace& ss, Scalar t0,
                               Scalar& tau_out) const noexcept;

    /// The Joseph update into preallocated U, K, V (n x r) and S (r x r), see update().
    StepStatus joseph(const Eigen::Ref<const MatrixX>& H, const Eigen::Ref<const MatrixX>& R, Eigen::Ref<MatrixX> U,
                      Eigen::Ref<MatrixX> K, Eigen::Ref<MatrixX> V, Eigen::Ref<MatrixX> S) noexcept;

    /// P <- (I - K H) P (I - K H)^T + K R K^T (product form: M = P - K (P H^T)^T = (I - K H) P, then
    /// M - (M H^T) K^T + K R K^T), x <- x - K (H x); U, V: n x r scratch.
    void apply_joseph(const Eigen::Ref<const MatrixX>& K, const Eigen::Ref<const MatrixX>& H,
                      const Eigen::Ref<const MatrixX>& R, Eigen::Ref<MatrixX> U, Eigen::Ref<MatrixX> V) noexcept;

    /// dt / T above which a Gauss-Markov state's response is taken in closed form instead of by its
    /// series (where Simpson's rule on exp(-2 u / T) would err by (dt / T)^4 / 180 = 3e-8 of a step).
    static constexpr Scalar stiff_ratio = Scalar(0.05);

    SensorErrors<Scalar> s_;
    ModelOptions<Scalar> o_;
    GaussMarkovBiases<Scalar> gm_;
    int n_nav_ = 9, n_ = 9;
    int i_ba_ = -1, i_bg_ = -1, i_ma_ = -1, i_mg_ = -1, i_ra_ = -1, i_rg_ = -1, i_sa_ = -1, i_sg_ = -1;
    std::vector<std::string> names_;
    std::vector<int> offsets_;
    VectorX x_;
    MatrixX P_;
    Eigen::Matrix<Scalar, 9, 6> G9_ = Eigen::Matrix<Scalar, 9, 6>::Zero();
    bool have_G_ = false;
    detail::propagator_workspace<Scalar> w_;
    int r_last_ = 0;                                  // rows of the last update (last_gain())
    Scalar t0_ = 0, dt_run_ = 0, resonant_tau_ = 0;  // time(): t0_ + k_run_ dt_run_
    std::size_t k_ = 0, k_run_ = 0;
};

// The members that carry the arithmetic, defined out of the class so that `extern template class`
// below keeps every translation unit but the library from compiling them again (a member
// defined in the class is inline, and GCC instantiates inline members for inlining).
template <typename Scalar_>
ErrorPropagator<Scalar_>::ErrorPropagator(const SensorErrors<Scalar>& sensor, const ModelOptions<Scalar>& model,
    const GaussMarkovBiases<Scalar>& gm)
    : s_(sensor), o_(model), gm_(gm) {
    s_.validate();
    o_.validate();
    gm_.validate();
    if (o_.model == ErrorModel::article) {
        s_ = article_frame(s_);
        gm_ = article_frame(gm_);
    }
    n_nav_ = o_.model == ErrorModel::local_level ? 10 : 9;
    int k = n_nav_;
    auto add = [&](const char* name, int size, bool present) {
        if (!present) return -1;
        names_.emplace_back(name);
        offsets_.push_back(k);
        const int at = k;
        k += size;
        return at;
    };
    const Vector3 ba = s_.accel_bias + s_.accel_bias_instability, bg = s_.gyro_bias + s_.gyro_bias_instability;
    i_ba_ = add("accel_bias", 3, !ba.isZero(Scalar(0)) || !s_.accel_rrw.isZero(Scalar(0)));
    i_bg_ = add("gyro_bias", 3, !bg.isZero(Scalar(0)) || !s_.gyro_rrw.isZero(Scalar(0)));
    i_ma_ = add("accel_gauss_markov", 3, !gm_.accel_sigma.isZero(Scalar(0)));
    i_mg_ = add("gyro_gauss_markov", 3, !gm_.gyro_sigma.isZero(Scalar(0)));
    i_ra_ = add("accel_trend", 3, !s_.accel_trend.isZero(Scalar(0)));
    i_rg_ = add("gyro_trend", 3, !s_.gyro_trend.isZero(Scalar(0)));
    const Eigen::Matrix<Scalar, 3, 3> Sa = s_.accel_scale_factor + s_.accel_misalignment;
    const Eigen::Matrix<Scalar, 3, 3> Sg = s_.gyro_scale_factor + s_.gyro_misalignment;
    i_sa_ = add("accel_scale_factor", 9, !Sa.isZero(Scalar(0)));
    i_sg_ = add("gyro_scale_factor", 9, !Sg.isZero(Scalar(0)));
    n_ = k;
    x_ = VectorX::Zero(n_);
    if (i_ba_ >= 0) x_.template segment<3>(i_ba_) = ba;
    if (i_bg_ >= 0) x_.template segment<3>(i_bg_) = bg;
    if (i_ra_ >= 0) x_.template segment<3>(i_ra_) = s_.accel_trend;
    if (i_rg_ >= 0) x_.template segment<3>(i_rg_) = s_.gyro_trend;
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) {
            if (i_sa_ >= 0) x_(i_sa_ + 3 * r + c) = Sa(r, c);
            if (i_sg_ >= 0) x_(i_sg_ + 3 * r + c) = Sg(r, c);
        }
    P_ = MatrixX::Zero(n_, n_);
    P_.diagonal() = x_.cwiseAbs2();  // random constants: 1-sigma = the given value
    // b and B are independent random constants: variance b^2 + B^2 (their signed sum is the mean)
    if (i_ba_ >= 0)
        P_.diagonal().template segment<3>(i_ba_) = s_.accel_bias.cwiseAbs2() + s_.accel_bias_instability.cwiseAbs2();
    if (i_bg_ >= 0)
        P_.diagonal().template segment<3>(i_bg_) = s_.gyro_bias.cwiseAbs2() + s_.gyro_bias_instability.cwiseAbs2();
    // dK and M are independent sources: variance dK_ij^2 + M_ij^2 per entry
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) {
            if (i_sa_ >= 0)
                P_(i_sa_ + 3 * r + c, i_sa_ + 3 * r + c) =
                    s_.accel_scale_factor(r, c) * s_.accel_scale_factor(r, c) + s_.accel_misalignment(r, c) * s_.accel_misalignment(r, c);
            if (i_sg_ >= 0)
                P_(i_sg_ + 3 * r + c, i_sg_ + 3 * r + c) =
                    s_.gyro_scale_factor(r, c) * s_.gyro_scale_factor(r, c) + s_.gyro_misalignment(r, c) * s_.gyro_misalignment(r, c);
        }
    if (i_ma_ >= 0) P_.diagonal().template segment<3>(i_ma_) = gm_.accel_sigma.cwiseAbs2();
    if (i_mg_ >= 0) P_.diagonal().template segment<3>(i_mg_) = gm_.gyro_sigma.cwiseAbs2();
    w_.resize(n_nav_, n_ - n_nav_, max_noise_columns);
}

template <typename Scalar_>
StepStatus ErrorPropagator<Scalar_>::try_step(Scalar dt, const TrajectorySample<Scalar>& sample,
    const Vector3& gravity_g) noexcept {
    if (o_.model != ErrorModel::article) return StepStatus::wrong_sample;
    if (!(sample.C_gb.allFinite() && sample.f_b.allFinite() && sample.omega_b.allFinite() && gravity_g.allFinite()))
        return StepStatus::non_finite_sample;
    return advance(dt, NavStateSpace(article_dynamics(sample, gravity_g)));
}

template <typename Scalar_>
StepStatus ErrorPropagator<Scalar_>::try_step(Scalar dt, const NavigationSample<Scalar>& sample) noexcept {
    if (o_.model != ErrorModel::local_level) return StepStatus::wrong_sample;
    if (!navigation_sample_ok(sample)) return StepStatus::non_finite_sample;
    return advance(dt, NavStateSpace(local_level_dynamics(sample, o_)));
}

template <typename Scalar_>
typename ErrorPropagator<Scalar_>::Discretization ErrorPropagator<Scalar_>::discretize(Scalar dt,
    const NavigationSample<Scalar>& sample) const {
    ALLANINS_CHECK(o_.model == ErrorModel::local_level, status_message(StepStatus::wrong_sample));
    ALLANINS_CHECK(navigation_sample_ok(sample), status_message(StepStatus::non_finite_sample));
    return discretization(dt, NavStateSpace(local_level_dynamics(sample, o_)));
}

template <typename Scalar_>
typename ErrorPropagator<Scalar_>::Discretization ErrorPropagator<Scalar_>::discretize(Scalar dt,
    const TrajectorySample<Scalar>& sample, const Vector3& gravity_g) const {
    ALLANINS_CHECK(o_.model == ErrorModel::article, status_message(StepStatus::wrong_sample));
    return discretization(dt, NavStateSpace(article_dynamics(sample, gravity_g)));
}

template <typename Scalar_>
StepStatus ErrorPropagator<Scalar_>::try_update(const Eigen::Ref<const MatrixX>& H,
    const Eigen::Ref<const MatrixX>& R) noexcept {
    const Eigen::Index r = H.rows();
    if (r < 1 || H.cols() != n_ || R.rows() != r || R.cols() != r) return StepStatus::bad_measurement;
    if (!H.allFinite() || !R.allFinite()) return StepStatus::bad_measurement;
    if (r <= detail::max_update_rows)
        return joseph(H, R, w_.U.leftCols(r), w_.K.leftCols(r), w_.V.leftCols(r), w_.S.topLeftCorner(r, r));
    MatrixX U(n_, r), K(n_, r), V(n_, r), S(r, r);
    const StepStatus st = joseph(H, R, U, K, V, S);
    r_last_ = 0;  // the gain was not kept
    return st;
}

template <typename Scalar_>
StepStatus ErrorPropagator<Scalar_>::try_apply_gain(const Eigen::Ref<const MatrixX>& K,
    const Eigen::Ref<const MatrixX>& H, const Eigen::Ref<const MatrixX>& R) noexcept {
    const Eigen::Index r = H.rows();
    if (r < 1 || r > detail::max_update_rows || H.cols() != n_ || K.rows() != n_ || K.cols() != r || R.rows() != r ||
        R.cols() != r || !K.allFinite() || !H.allFinite() || !R.allFinite())
        return StepStatus::bad_measurement;
    apply_joseph(K, H, R, w_.U.leftCols(r), w_.V.leftCols(r));
    return StepStatus::ok;
}

template <typename Scalar_>
void ErrorPropagator<Scalar_>::set_navigation_covariance(const Eigen::Ref<const MatrixX>& P0) {
    ALLANINS_CHECK(P0.rows() == n_nav_ && P0.cols() == n_nav_, "ErrorPropagator::set_navigation_covariance: need ",
                   n_nav_, " x ", n_nav_, ", got ", P0.rows(), " x ", P0.cols());
    ALLANINS_CHECK(P0.allFinite() && (P0 - P0.transpose()).cwiseAbs().maxCoeff() <= Scalar(0),
                   "ErrorPropagator::set_navigation_covariance: the matrix must be finite and symmetric");
    P_.topLeftCorner(n_nav_, n_nav_) = P0;
    P_.topRightCorner(n_nav_, n_ - n_nav_).setZero();
    P_.bottomLeftCorner(n_ - n_nav_, n_nav_).setZero();
}

template <typename Scalar_>
Matrix9<Scalar_> ErrorPropagator<Scalar_>::covariance() const {
    Matrix9<Scalar> P = P_.template topLeftCorner<9, 9>();
    if (have_G_) {
        Eigen::Matrix<Scalar, 6, 1> q2;
        q2 << s_.accel_quantization.cwiseAbs2(), s_.gyro_quantization.cwiseAbs2();
        P += G9_ * q2.asDiagonal() * G9_.transpose();
    }
    return P;
}


template <typename Scalar_>
typename ErrorPropagator<Scalar_>::Discretization ErrorPropagator<Scalar_>::discretization(Scalar dt,
    const NavStateSpace& ss) const {
    detail::propagator_workspace<Scalar> w(n_nav_, n_ - n_nav_, max_noise_columns);
    Scalar tau = 0;
    const StepStatus st = discretize_into(w, dt, ss, time(), tau);
    if (st == StepStatus::resonance)
        detail::throw_invalid("ErrorPropagator::discretize: Gauss-Markov correlation time ", tau,
                              " s resonates with the navigation dynamics (F + I / T singular); change dt or T");
    ALLANINS_CHECK(st == StepStatus::ok, "ErrorPropagator::discretize: dt must be finite and > 0 s, got ", dt);
    const int N = n_nav_, m = n_ - N;
    Discretization d{MatrixX::Zero(n_, n_), MatrixX::Zero(n_, n_)};
    d.Phi.topLeftCorner(N, N) = w.Phi;
    d.Phi.topRightCorner(N, m) = w.Gamma;
    d.Phi.bottomRightCorner(m, m).diagonal() = w.e;
    d.Qd.topLeftCorner(N, N) = w.Qnn;
    d.Qd.topRightCorner(N, m) = w.Qns;
    d.Qd.bottomLeftCorner(m, N) = w.Qns.transpose();
    d.Qd.bottomRightCorner(m, m).diagonal() = w.qs;
    return d;
}

template <typename Scalar_>
StepStatus ErrorPropagator<Scalar_>::advance(Scalar dt, const NavStateSpace& ss) noexcept {
    Scalar tau = 0;
    const StepStatus st = discretize_into(w_, dt, ss, time(), tau);
    if (st != StepStatus::ok) {
        resonant_tau_ = tau;
        return st;
    }
    const int N = n_nav_, m = n_ - N;
    auto& w = w_;
    auto Pnn = P_.topLeftCorner(N, N);
    auto Pns = P_.topRightCorner(N, m);
    auto Psn = P_.bottomLeftCorner(m, N);
    auto Pss = P_.bottomRightCorner(m, m);
    w.X.noalias() = w.Phi * Pns;
    w.X.noalias() += w.Gamma * Pss;
    w.Y.noalias() = w.Phi * Pnn;
    w.Y.noalias() += w.Gamma * Psn;
    Pnn.noalias() = w.Y * w.Phi.transpose();
    Pnn.noalias() += w.X * w.Gamma.transpose();
    Pnn += w.Qnn;
    for (int j = 0; j < m; ++j) Pns.col(j) = w.X.col(j) * w.e(j) + w.Qns.col(j);
    for (int j = 0; j < m; ++j)
        for (int i = 0; i < m; ++i) Pss(i, j) *= w.e(i) * w.e(j);
    Pss.diagonal() += w.qs;
    for (int j = 0; j < N; ++j)
        for (int i = 0; i < j; ++i) Pnn(i, j) = Pnn(j, i) = (Pnn(i, j) + Pnn(j, i)) / Scalar(2);
    Psn = Pns.transpose();
    // the mean
    w.xn.noalias() = w.Phi * x_.head(N);
    w.xn.noalias() += w.Gamma * x_.tail(m);
    x_.head(N) = w.xn;
    x_.tail(m) = x_.tail(m).cwiseProduct(w.e);
    ++k_;
    if (k_run_ == 0 || dt != dt_run_) {
        t0_ = time();
        dt_run_ = dt;
        k_run_ = 0;
    }
    ++k_run_;
    G9_ = ss.G.topRows(9);
    have_G_ = true;
    return StepStatus::ok;
}

template <typename Scalar_>
StepStatus ErrorPropagator<Scalar_>::discretize_into(detail::propagator_workspace<Scalar>& w, Scalar h,
    const NavStateSpace& ss, Scalar t0, Scalar& tau_out) const noexcept {
    if (!(std::isfinite(h) && h > Scalar(0))) return StepStatus::invalid_dt;
    using NavM = detail::nav_matrix<Scalar>;
    using NavV = detail::nav_vector<Scalar>;
    using NavG = Eigen::Matrix<Scalar, Eigen::Dynamic, 6, 0, 10, 6>;
    const int N = n_nav_;
    const Scalar eps = std::numeric_limits<Scalar>::epsilon();
    w.A = ss.F;
    const Scalar hh = h / Scalar(2);
    w.term.setIdentity(N, N);
    w.Phih.setIdentity(N, N);
    w.Psi1h = NavM::Identity(N, N) * hh;
    w.Psi2h = NavM::Identity(N, N) * (hh * hh / Scalar(2));
    for (int k = 1; k <= 60; ++k) {  // (A hh)^k / k!
        w.Y.noalias() = w.term * w.A;
        w.term = w.Y * (hh / Scalar(k));
        w.Phih += w.term;
        w.Psi1h += w.term * (hh / Scalar(k + 1));
        w.Psi2h += w.term * (hh * hh / Scalar((k + 1) * (k + 2)));
        // the next terms are below rounding of the sum (whose identity part is >= 1): Psi1 and Psi2
        // take the same terms times hh / (k + 1) and hh^2 / ((k + 1) (k + 2)), below theirs too
        if (w.term.cwiseAbs().maxCoeff() <= eps * w.Phih.cwiseAbs().maxCoeff()) break;
    }
    w.Phi.noalias() = w.Phih * w.Phih;
    w.Psi1 = w.Psi1h;
    w.Psi1.noalias() += w.Phih * w.Psi1h;
    w.Psi2 = w.Psi2h + hh * w.Psi1h;
    w.Psi2.noalias() += w.Phih * w.Psi2h;
    const NavG G = ss.G;
    NavG PG, PGh, P2G;
    PG.noalias() = w.Psi1 * G;
    PGh.noalias() = w.Psi1h * G;
    P2G.noalias() = w.Psi2 * G;
    w.Gamma.setZero();
    w.Gammah.setZero();
    w.e.setOnes();
    w.qs.setZero();
    w.Qns.setZero();
    // white noise of the sensors: six columns G diag(n) at u = 0
    int r = 0;
    Eigen::Matrix<Scalar, 6, 1> nw;
    nw << s_.accel_vrw.cwiseAbs(), s_.gyro_arw.cwiseAbs();
    Eigen::Matrix<Scalar, Eigen::Dynamic, max_noise_columns, 0, 10, max_noise_columns> L0(N, max_noise_columns);
    L0.setZero();
    for (int c = 0; c < 6; ++c) {
        if (nw(c) == Scalar(0)) continue;
        L0.col(r) = G.col(c) * nw(c);
        w.W1.col(r).noalias() = w.Phih * L0.col(r);
        w.W2.col(r).noalias() = w.Phi * L0.col(r);
        ++r;
    }
    const int N0 = N;
    auto sensor = [&](int at) { return at - N0; };
    // biases (random constants, and rate random walks)
    auto bias = [&](int at, int gcol, const Vector3& rrw) {
        if (at < 0) return;
        for (int a = 0; a < 3; ++a) {
            const int j = sensor(at) + a;
            w.Gamma.col(j) = PG.col(gcol + a);
            w.Gammah.col(j) = PGh.col(gcol + a);
            const Scalar q = std::abs(rrw(a));
            if (q == Scalar(0)) continue;
            w.qs(j) = q * q * h;
            w.W1.col(r) = w.Gammah.col(j) * q;
            w.W2.col(r) = w.Gamma.col(j) * q;
            w.Qns.col(j) = (Scalar(4) * w.W1.col(r) + w.W2.col(r)) * (q * h / Scalar(6));
            ++r;
        }
    };
    bias(i_ba_, 0, s_.accel_rrw);
    bias(i_bg_, 3, s_.gyro_rrw);
    auto trend = [&](int at, int gcol) {
        if (at < 0) return;
        for (int a = 0; a < 3; ++a) w.Gamma.col(sensor(at) + a) = t0 * PG.col(gcol + a) + P2G.col(gcol + a);
    };
    trend(i_ra_, 0);
    trend(i_rg_, 3);
    const Vector3 ua = s_.accel_scale_factor_input == ScaleFactorInput::kinematic_acceleration ? ss.a_b : ss.f_b;
    for (int rr = 0; rr < 3; ++rr)  // e_i = sum_j S_ij u_j: d e / d S_ij = u_j along row i
        for (int c = 0; c < 3; ++c) {
            if (i_sa_ >= 0) w.Gamma.col(sensor(i_sa_) + 3 * rr + c) = PG.col(rr) * ua(c);
            if (i_sg_ >= 0) w.Gamma.col(sensor(i_sg_) + 3 * rr + c) = PG.col(3 + rr) * ss.omega_b(c);
        }
    w.Qnn.setZero();
    // Gauss-Markov states
    StepStatus status = StepStatus::ok;
    auto gauss_markov = [&](int at, int gcol, const Vector3& sigma, const Vector3& tau) {
        if (at < 0) return;
        for (int a = 0; a < 3; ++a) {
            const int j = sensor(at) + a;
            const Scalar lam = Scalar(1) / tau(a), e = std::exp(-lam * h), eh = std::exp(-lam * hh);
            const Scalar q = Scalar(2) * sigma(a) * sigma(a) * lam, sq = std::sqrt(q);
            const NavV b = G.col(gcol + a);
            w.e(j) = e;
            w.qs(j) = sigma(a) * sigma(a) * (Scalar(1) - e * e);
            if (lam * h <= stiff_ratio) {
                for (const auto& [hs, out] : {std::pair<Scalar, int>{h, 0}, std::pair<Scalar, int>{hh, 1}}) {
                    // sum_k ((A + lam I) hs)^k hs b / (k + 1)!
                    NavV t = b * hs, sum = t, tmp;
                    for (int k = 1; k <= 60; ++k) {
                        tmp.noalias() = w.A * t;
                        t = (tmp + lam * t) * (hs / Scalar(k + 1));
                        sum += t;
                        if (t.cwiseAbs().maxCoeff() <= eps * sum.cwiseAbs().maxCoeff()) break;
                    }
                    (out == 0 ? w.Gamma : w.Gammah).col(j) = sum * std::exp(-lam * hs);
                }
                if (q != Scalar(0)) {
                    w.W1.col(r) = w.Gammah.col(j) * sq;
                    w.W2.col(r) = w.Gamma.col(j) * sq;
                    w.Qns.col(j) = (Scalar(4) * eh * w.W1.col(r) + e * w.W2.col(r)) * (sq * h / Scalar(6));
                    ++r;
                }
                continue;
            }
            NavM Ap = w.A, Am = w.A;
            Ap.diagonal().array() += lam;
            Am.diagonal().array() -= lam;
            const Eigen::PartialPivLU<NavM> lp(Ap), lm(Am);
            const Scalar floor = Scalar(1e3) * eps;
            if (!(lp.rcond() > floor) || !(lm.rcond() > floor)) {
                status = StepStatus::resonance;
                tau_out = tau(a);
                return;
            }
            const NavV k = -lp.solve(b);
            NavV Pk;
            Pk.noalias() = w.Phi * k;
            w.Gamma.col(j) = e * k - Pk;
            if (q == Scalar(0)) continue;
            const NavV Jk = lm.solve(e * Pk - k);
            const Scalar c2 = (Scalar(1) - e * e) / (Scalar(2) * lam);
            w.Qnn.noalias() += q * (c2 * k * k.transpose() - Jk * k.transpose() - k * Jk.transpose());
            w.Qns.col(j) = q * (c2 * k - Jk);
            // the smooth part s(u): a navigation-only column through Simpson's rule
            L0.col(r) = k * sq;
            w.W1.col(r).noalias() = w.Phih * L0.col(r);
            w.W2.col(r) = Pk * sq;
            ++r;
        }
    };
    gauss_markov(i_ma_, 0, gm_.accel_sigma, gm_.accel_tau);
    gauss_markov(i_mg_, 3, gm_.gyro_sigma, gm_.gyro_tau);
    if (status != StepStatus::ok) return status;
    // Simpson: h / 6 (L0 L0^T + 4 W1 W1^T + W2 W2^T) over the navigation rows
    if (r > 0) {
        const auto l0 = L0.leftCols(r);
        const auto w1 = w.W1.leftCols(r), w2 = w.W2.leftCols(r);
        w.Y.noalias() = l0 * l0.transpose();
        w.Y.noalias() += Scalar(4) * w1 * w1.transpose();
        w.Y.noalias() += w2 * w2.transpose();
        w.Qnn += w.Y * (h / Scalar(6));
    }
    return StepStatus::ok;
}

template <typename Scalar_>
StepStatus ErrorPropagator<Scalar_>::joseph(const Eigen::Ref<const MatrixX>& H, const Eigen::Ref<const MatrixX>& R,
    Eigen::Ref<MatrixX> U, Eigen::Ref<MatrixX> K, Eigen::Ref<MatrixX> V, Eigen::Ref<MatrixX> S) noexcept {
    U.noalias() = P_ * H.transpose();
    S.noalias() = H * U;
    S += R;
    for (Eigen::Index j = 0; j < S.cols(); ++j)
        for (Eigen::Index i = 0; i < j; ++i) S(i, j) = S(j, i) = (S(i, j) + S(j, i)) / Scalar(2);
    Eigen::LLT<Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic, 0, detail::max_update_rows, detail::max_update_rows>> llt;
    Eigen::LLT<MatrixX> llt_big;
    const bool small = S.rows() <= detail::max_update_rows;
    if (small) llt.compute(S); else llt_big.compute(S);
    if ((small ? llt.info() : llt_big.info()) != Eigen::Success) return StepStatus::not_positive_definite;
    K = U;  // K = U S^-1 = U L^-T L^-1
    if (small) {
        llt.matrixU().template solveInPlace<Eigen::OnTheRight>(K);
        llt.matrixL().template solveInPlace<Eigen::OnTheRight>(K);
    } else {
        llt_big.matrixU().template solveInPlace<Eigen::OnTheRight>(K);
        llt_big.matrixL().template solveInPlace<Eigen::OnTheRight>(K);
    }
    if (!K.allFinite()) return StepStatus::not_positive_definite;
    r_last_ = static_cast<int>(H.rows());
    apply_joseph(K, H, R, U, V);
    return StepStatus::ok;
}

template <typename Scalar_>
void ErrorPropagator<Scalar_>::apply_joseph(const Eigen::Ref<const MatrixX>& K, const Eigen::Ref<const MatrixX>& H,
    const Eigen::Ref<const MatrixX>& R, Eigen::Ref<MatrixX> U, Eigen::Ref<MatrixX> V) noexcept {
    U.noalias() = P_ * H.transpose();
    auto& M = w_.M;
    M = P_;
    M.noalias() -= K * U.transpose();
    V.noalias() = M * H.transpose();
    U.noalias() = K * R;
    U -= V;
    P_ = M;
    P_.noalias() += U * K.transpose();
    for (int j = 0; j < n_; ++j)
        for (int i = 0; i < j; ++i) P_(i, j) = P_(j, i) = (P_(i, j) + P_(j, i)) / Scalar(2);
    // the mean error: x <- x - K (H x), H x taken before the change (into V's first column)
    for (Eigen::Index c = 0; c < H.rows(); ++c) V(c, 0) = H.row(c).dot(x_);
    for (Eigen::Index c = 0; c < H.rows(); ++c) x_ -= K.col(c) * V(c, 0);
}


using ErrorPropagatord = ErrorPropagator<double>;
using ErrorPropagatorf = ErrorPropagator<float>;

#if !defined(ALLANINS_HEADER_ONLY)
// compiled once, in liballanins (src/error_model_double.cpp, src/error_model_float.cpp)
extern template class ErrorPropagator<double>;
extern template class ErrorPropagator<float>;
#endif

}  // namespace allanins
