#pragma once
/// @file
/// @brief Propagation of any error model given in the state-space form of error_dynamics.hpp: the
/// envelope, the response to random constants, the Lyapunov equation of the white noise (augmented by
/// the rate-random-walk states) and the response to per-tick increments. This is the reference that
/// the article's fast kernels are tested against, and the implementation of every other model.
///
/// A model provider M has `static constexpr int N` (states), `ErrorStateSpace<Scalar, N> at(Scalar t)`
/// (t since the start) and `bool constant()` (the state space does not depend on t).

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <type_traits>
#include <vector>

#include <Eigen/Core>

#include "allanins/detail/sqrt_time.hpp"
#include "allanins/error_dynamics.hpp"
#include "allanins/rk4.hpp"
#include "allanins/sensor_errors.hpp"
#include "allanins/trajectory.hpp"

namespace allanins::detail {

/// The article model on a trajectory, as a model provider.
template <typename Scalar>
class article_model {
public:
    static constexpr int N = 9;
    explicit article_model(const Trajectory<Scalar>& traj)
        : traj_(&traj), t_start_(traj.t_begin()), constant_(traj.inputs_constant()) {
        if (constant_) ss0_ = article_dynamics(traj.sample(t_start_), traj.gravity_g());
    }
    ErrorStateSpace<Scalar, 9> at(Scalar t) const {
        return constant_ ? ss0_ : article_dynamics(traj_->sample(t_start_ + t), traj_->gravity_g());
    }
    bool constant() const { return constant_; }

private:
    const Trajectory<Scalar>* traj_;
    Scalar t_start_;
    bool constant_;
    ErrorStateSpace<Scalar, 9> ss0_;
};

/// A model provider of ten states that refers to another one (a nine-state model gets a tenth state
/// with no dynamics and no input, which changes none of the nine): the recorded generic runs
/// (generic_envelope_record, generic_covariance_record) take it, so that they are compiled once per
/// Scalar, in liballanins, for every model (the local-level one there, the article one and the tests'
/// own providers in the tests). The referred provider must outlive it.
template <typename Scalar>
class model_ref {
public:
    static constexpr int N = 10;
    template <typename Model, typename = std::enable_if_t<!std::is_same_v<std::decay_t<Model>, model_ref>>>
    model_ref(const Model& m)  // NOLINT: implicit, as a reference
        : obj_(&m),
          at_([](const void* o, Scalar t) -> ErrorStateSpace<Scalar, 10> {
              const Model& model = *static_cast<const Model*>(o);
              if constexpr (Model::N == 10)
                  return model.at(t);
              else
                  return widen(model.at(t));
          }),
          constant_(m.constant()) {
        static_assert(Model::N <= 10, "model_ref: at most ten states");
    }
    ErrorStateSpace<Scalar, 10> at(Scalar t) const { return at_(obj_, t); }
    bool constant() const { return constant_; }

private:
    template <int M>
    static ErrorStateSpace<Scalar, 10> widen(const ErrorStateSpace<Scalar, M>& ss) {
        ErrorStateSpace<Scalar, 10> w;
        w.F.template topLeftCorner<M, M>() = ss.F;
        w.G.template topRows<M>() = ss.G;
        w.f_b = ss.f_b;
        w.a_b = ss.a_b;
        w.omega_b = ss.omega_b;
        return w;
    }
    const void* obj_;
    ErrorStateSpace<Scalar, 10> (*at_)(const void*, Scalar);
    bool constant_;
};

/// Caches the state space of the last stage time (RK4 stages 2 and 3 share one, stage 1 is the previous
/// stage 4).
template <typename Scalar, typename Model>
struct generic_cache {
    const Model* model;
    ErrorStateSpace<Scalar, Model::N> ss;
    Scalar cached_t = std::numeric_limits<Scalar>::quiet_NaN();
    explicit generic_cache(const Model& m) : model(&m) {
        if (m.constant()) ss = m.at(Scalar(0));
    }
    const ErrorStateSpace<Scalar, Model::N>& at(Scalar t) {
        if (!model->constant() && !(t == cached_t)) {
            ss = model->at(t);
            cached_t = t;
        }
        return ss;
    }
};

/// Envelope runs of terms.size() sets of sensor errors at once, from zero states, in u = sqrt(t):
///     dX/du = 2u (F X + G E(t)) + G Nsing,   t = u^2,
/// E the smooth input of each column, Nsing the coefficients of n / (2 sqrt(t)).
/// observer(k, t_k, X_k) with X_k an N x m matrix, quantization offsets G (Q_a, Q_g) added.
template <typename Scalar, typename Model, typename Observer>
void generic_envelope(const Model& model, const std::vector<ins_terms<Scalar>>& terms, Scalar dt, std::size_t n_steps,
                      Observer&& observer) {
    constexpr int N = Model::N;
    using X = Eigen::Matrix<Scalar, N, Eigen::Dynamic>;
    const Eigen::Index m = static_cast<Eigen::Index>(terms.size());
    Eigen::Matrix<Scalar, 6, Eigen::Dynamic> Ns(6, m), Q(6, m);
    bool any_q = false;
    for (Eigen::Index j = 0; j < m; ++j) {
        const auto& T = terms[static_cast<std::size_t>(j)];
        Ns.col(j) = ins_singular_input(T);
        Q.col(j) << T.Q_a, T.Q_g;
        any_q = any_q || !Q.col(j).isZero(Scalar(0));
    }
    generic_cache<Scalar, Model> cache(model);
    auto inputs = [&](Scalar t, const ErrorStateSpace<Scalar, N>& ss) {
        Eigen::Matrix<Scalar, 6, Eigen::Dynamic> E(6, m);
        for (Eigen::Index j = 0; j < m; ++j) E.col(j) = ins_smooth_input(terms[static_cast<std::size_t>(j)], ss, t);
        return E;
    };
    auto rhs = [&](Scalar u, const X& x) -> X {
        const Scalar t = u * u;
        const auto& ss = cache.at(t);
        const Scalar two_u = Scalar(2) * u;
        return two_u * (ss.F * x + ss.G * inputs(t, ss)) + ss.G * Ns;
    };
    X x = X::Zero(N, m);
    observer(std::size_t(0), Scalar(0), static_cast<const X&>(x));
    Scalar u = Scalar(0);
    for (std::size_t k = 0; k < n_steps; ++k) {
        ins_sqrt_t_step(rhs, u, x, k, dt);
        const Scalar t_k = static_cast<Scalar>(k + 1) * dt;
        if (any_q) {
            const X y = x + cache.at(u * u).G * Q;
            observer(k + 1, t_k, static_cast<const X&>(y));
        } else {
            observer(k + 1, t_k, static_cast<const X&>(x));
        }
    }
}

/// exp(A) by scaling and squaring: A / 2^s with ||A / 2^s||_inf <= 1/2, a degree-16 Taylor polynomial
/// (remainder below 1e-20 of the identity), then s squarings.
template <typename M>
M ins_expm(const M& A) {
    using Scalar = typename M::Scalar;
    const double norm = double(A.cwiseAbs().rowwise().sum().maxCoeff());
    const int s = norm > 0.5 ? static_cast<int>(std::ceil(std::log2(norm / 0.5))) : 0;
    const M As = A / Scalar(std::ldexp(1.0, s));
    M term = M::Identity(A.rows(), A.cols()), sum = term;
    for (int k = 1; k <= 16; ++k) {
        term = (term * As) / Scalar(k);
        sum += term;
    }
    for (int i = 0; i < s; ++i) sum = (sum * sum).eval();
    return sum;
}

/// The exact discretisation of P' = A P + P A^T + Q over h (Van Loan, "Computing integrals involving
/// the matrix exponential", IEEE TAC 23(3), 1978): Phi = exp(A h), Qd = int_0^h exp(A s) Q exp(A^T s) ds.
template <typename MX>
void ins_van_loan(const MX& A, const MX& Q, typename MX::Scalar h, MX& Phi, MX& Qd) {
    const Eigen::Index n = A.rows();
    Eigen::Matrix<typename MX::Scalar, Eigen::Dynamic, Eigen::Dynamic> H =
        Eigen::Matrix<typename MX::Scalar, Eigen::Dynamic, Eigen::Dynamic>::Zero(2 * n, 2 * n);
    H.topLeftCorner(n, n) = -A * h;
    H.topRightCorner(n, n) = Q * h;
    H.bottomRightCorner(n, n) = A.transpose() * h;
    const auto E = ins_expm(H);
    Phi = E.bottomRightCorner(n, n).transpose();
    Qd = Phi * E.topRightCorner(n, n);
}

/// ins_van_loan for stiff A (e.g. a Gauss-Markov rate 1 / T >> 1 / h, where exp(-A h) in the Van Loan
/// block overflows): the Van Loan pair over h / 2^s with ||A h / 2^s||_inf <= 1/2, then s doublings
/// Qd(2 h) = Qd(h) + Phi(h) Qd(h) Phi(h)^T, Phi(2 h) = Phi(h)^2.
template <typename MX>
void ins_van_loan_stiff(const MX& A, const MX& Q, typename MX::Scalar h, MX& Phi, MX& Qd) {
    const double norm = double(A.cwiseAbs().rowwise().sum().maxCoeff()) * double(h);
    const int s = norm > 0.5 ? static_cast<int>(std::ceil(std::log2(norm / 0.5))) : 0;
    ins_van_loan(A, Q, h / typename MX::Scalar(std::ldexp(1.0, s)), Phi, Qd);
    for (int i = 0; i < s; ++i) {
        Qd = (Qd + Phi * Qd * Phi.transpose()).eval();
        Phi = (Phi * Phi).eval();
    }
}

// The exponential and the Van Loan pairs always run in double (every caller casts to MatrixXd first):
// compiled once, in liballanins (src/propagation_double.cpp), for the float propagation and the tests too.
#define ALLANINS_VAN_LOAN_INSTANCES(X)                                                                     \
    X Eigen::MatrixXd ins_expm<Eigen::MatrixXd>(const Eigen::MatrixXd&);                                 \
    X void ins_van_loan<Eigen::MatrixXd>(const Eigen::MatrixXd&, const Eigen::MatrixXd&, double, Eigen::MatrixXd&, \
                                         Eigen::MatrixXd&);                                               \
    X void ins_van_loan_stiff<Eigen::MatrixXd>(const Eigen::MatrixXd&, const Eigen::MatrixXd&, double,     \
                                               Eigen::MatrixXd&, Eigen::MatrixXd&);
#if !defined(ALLANINS_HEADER_ONLY)
ALLANINS_VAN_LOAN_INSTANCES(extern template)
#endif

/// The covariance of the first-order Gauss-Markov biases gm (b' = -b / T + w, from their stationary
/// 1-sigma) on time-invariant dynamics, exactly: the states augmented by the six Gauss-Markov states,
/// P0 = diag(0, sigma^2), advanced by ins_van_loan_stiff over each output interval (any dt / T).
/// observer(k, t_k, P_k) at k = 0, stride, ..., n with P_k the N x N block of the error states.
template <typename Scalar, typename Model, typename Observer>
void generic_gauss_markov_constant(const Model& model, const GaussMarkovBiases<Scalar>& gm, Scalar dt,
                                   std::size_t n_steps, std::size_t stride, Observer&& observer) {
    constexpr int N = Model::N;
    const auto ss = model.at(Scalar(0));
    using MD = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic>;
    MD A = MD::Zero(N + 6, N + 6), Q = MD::Zero(N + 6, N + 6), P = MD::Zero(N + 6, N + 6);
    A.topLeftCorner(N, N) = ss.F.template cast<double>();
    A.block(0, N, N, 6) = ss.G.template cast<double>();
    Eigen::Matrix<double, 6, 1> tau, sigma;
    tau << gm.accel_tau.template cast<double>(), gm.gyro_tau.template cast<double>();
    sigma << gm.accel_sigma.template cast<double>(), gm.gyro_sigma.template cast<double>();
    for (int i = 0; i < 6; ++i) {
        A(N + i, N + i) = -1.0 / tau(i);
        Q(N + i, N + i) = 2.0 * sigma(i) * sigma(i) / tau(i);
        P(N + i, N + i) = sigma(i) * sigma(i);
    }
    MD Phi_s, Qd_s, Phi_r, Qd_r;
    ins_van_loan_stiff(A, Q, double(dt) * double(stride), Phi_s, Qd_s);
    const std::size_t rest = n_steps % stride;
    if (rest) ins_van_loan_stiff(A, Q, double(dt) * double(rest), Phi_r, Qd_r);
    observer(std::size_t(0), Scalar(0), P.topLeftCorner(N, N).template cast<Scalar>().eval());
    ins_strided_jumps(n_steps, stride, [&](std::size_t, std::size_t k1) {
        const bool full = (k1 % stride) == 0;
        P = ((full ? Phi_s : Phi_r) * P * (full ? Phi_s : Phi_r).transpose() + (full ? Qd_s : Qd_r)).eval();
        observer(k1, static_cast<Scalar>(k1) * dt, P.topLeftCorner(N, N).template cast<Scalar>().eval());
    });
}

/// Jumps of `stride` steps (and a last, shorter one to n) for time-invariant dynamics: calls
/// jump(k_from, k_to) for each; returns nothing. Shared by the constant-dynamics paths.
template <typename Jump>
void ins_strided_jumps(std::size_t n_steps, std::size_t stride, Jump&& jump) {
    for (std::size_t k = 0; k < n_steps;) {
        const std::size_t k1 = std::min(n_steps, k + stride);
        jump(k, k1);
        k = k1;
    }
}

/// The Lyapunov equation P' = F_a P + P F_a^T + G_a Qc G_a^T of the white noise (PSD q_white over e)
/// and, when q_rrw is not zero, the rate random walks as six more states b (e gets + b, b' = white of
/// PSD q_rrw): F_a = [F G; 0 0]. RK4 in t. observer(k, t_k, P_k) with P_k the N x N block of the
/// error states.
template <typename Scalar, typename Model, typename Observer>
void generic_lyapunov(const Model& model, const Eigen::Matrix<Scalar, 6, 1>& q_white,
                      const Eigen::Matrix<Scalar, 6, 1>& q_rrw, Scalar dt, std::size_t n_steps, Observer&& observer,
                      std::size_t stride = 1) {
    constexpr int N = Model::N;
    const bool rrw = !q_rrw.isZero(Scalar(0));
    const Eigen::Index M = N + (rrw ? 6 : 0);
    using MX = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic, 0, N + 6, N + 6>;
    if (model.constant()) {
        // Time-invariant dynamics: the exact transition over each output interval (observer called at
        // k = 0, stride, 2 stride, ..., n), instead of stride RK4 steps.
        const auto ss = model.at(Scalar(0));
        using MD = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic>;
        MD A = MD::Zero(M, M), Q = MD::Zero(M, M);
        A.topLeftCorner(N, N) = ss.F.template cast<double>();
        if (rrw) A.block(0, N, N, 6) = ss.G.template cast<double>();
        Q.topLeftCorner(N, N) = (ss.G * q_white.asDiagonal() * ss.G.transpose()).template cast<double>();
        if (rrw) Q.block(N, N, 6, 6).diagonal() = q_rrw.template cast<double>();
        MD Phi_s, Qd_s, Phi_r, Qd_r;
        ins_van_loan(A, Q, double(dt) * double(stride), Phi_s, Qd_s);
        const std::size_t rest = n_steps % stride;
        if (rest) ins_van_loan(A, Q, double(dt) * double(rest), Phi_r, Qd_r);
        MD P = MD::Zero(M, M);
        observer(std::size_t(0), Scalar(0), P.template topLeftCorner<N, N>().template cast<Scalar>().eval());
        ins_strided_jumps(n_steps, stride, [&](std::size_t, std::size_t k1) {
            const bool full = (k1 % stride) == 0;
            const MD& Phi = full ? Phi_s : Phi_r;
            P = (Phi * P * Phi.transpose() + (full ? Qd_s : Qd_r)).eval();
            observer(k1, static_cast<Scalar>(k1) * dt, P.template topLeftCorner<N, N>().template cast<Scalar>().eval());
        });
        return;
    }
    generic_cache<Scalar, Model> cache(model);
    auto rhs = [&](Scalar t, const MX& P) -> MX {
        const auto& ss = cache.at(t);
        MX Fa = MX::Zero(M, M);
        Fa.template topLeftCorner<N, N>() = ss.F;
        if (rrw) Fa.block(0, N, N, 6) = ss.G;
        MX FP = Fa * P;
        MX d = FP + FP.transpose();
        d.template topLeftCorner<N, N>() += ss.G * q_white.asDiagonal() * ss.G.transpose();
        if (rrw) d.block(N, N, 6, 6).diagonal() += q_rrw;
        return d;
    };
    MX P = MX::Zero(M, M);
    observer(std::size_t(0), Scalar(0), P.template topLeftCorner<N, N>().eval());
    Scalar t = Scalar(0);
    for (std::size_t k = 0; k < n_steps; ++k) {
        const Scalar h = static_cast<Scalar>(k + 1) * dt - t;
        P = rk4_step(rhs, t, P, h);
        t = t + h;
        observer(k + 1, t, P.template topLeftCorner<N, N>().eval());
    }
}

/// The responses to random constants (no singular or random-walk terms) for time-invariant dynamics,
/// exactly: z = (x, w1, w2) with x' = F x + G w1, w1' = w2, w2' = 0, w1(0) = the constant input,
/// w2 = the trend, advanced by exp over each output interval. observer(k, t_k, X_k), k = 0, stride, ..., n.
template <typename Scalar, typename Model, typename Observer>
void generic_constant_response(const Model& model, const std::vector<ins_terms<Scalar>>& terms, Scalar dt,
                               std::size_t n_steps, std::size_t stride, Observer&& observer) {
    constexpr int N = Model::N;
    const auto ss = model.at(Scalar(0));
    const Eigen::Index m = static_cast<Eigen::Index>(terms.size()), Z = N + 12;
    using MD = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic>;
    MD A = MD::Zero(Z, Z);
    A.topLeftCorner(N, N) = ss.F.template cast<double>();
    A.block(0, N, N, 6) = ss.G.template cast<double>();
    A.block(N, N + 6, 6, 6).setIdentity();
    MD X = MD::Zero(Z, m);
    for (Eigen::Index j = 0; j < m; ++j) {
        const auto& T = terms[static_cast<std::size_t>(j)];
        X.col(j).segment(N, 6) = ins_smooth_input(T, ss, Scalar(0)).template cast<double>();
        X.col(j).segment(N + 6, 3) = T.R_a.template cast<double>();
        X.col(j).segment(N + 9, 3) = T.R_g.template cast<double>();
    }
    const MD Phi_s = ins_expm((A * (double(dt) * double(stride))).eval());
    const std::size_t rest = n_steps % stride;
    const MD Phi_r = rest ? ins_expm((A * (double(dt) * double(rest))).eval()) : MD();
    using XS = Eigen::Matrix<Scalar, N, Eigen::Dynamic>;
    observer(std::size_t(0), Scalar(0), XS(X.topRows(N).template cast<Scalar>()));
    ins_strided_jumps(n_steps, stride, [&](std::size_t, std::size_t k1) {
        X = ((k1 % stride) == 0 ? Phi_s : Phi_r) * X;
        observer(k1, static_cast<Scalar>(k1) * dt, XS(X.topRows(N).template cast<Scalar>()));
    });
}

/// The response to per-tick sensor error increments, each held as a constant rate over its tick:
/// x' = F x + G (dv_k, dtheta_k) / dt on tick k. RK4 in t. observer(k, t_k, x_k) with x_k an N-vector.
template <typename Scalar, typename Model, typename DTheta, typename DV, typename Observer>
void generic_increments(const Model& model, Scalar dt, std::size_t n_steps, const DTheta& dtheta_b, const DV& dv_b,
                        Observer&& observer) {
    constexpr int N = Model::N;
    using V = Eigen::Matrix<Scalar, N, 1>;
    generic_cache<Scalar, Model> cache(model);
    Eigen::Matrix<Scalar, 6, 1> rate;
    auto rhs = [&](Scalar t, const V& x) -> V {
        const auto& ss = cache.at(t);
        return ss.F * x + ss.G * rate;
    };
    V x = V::Zero();
    observer(std::size_t(0), Scalar(0), static_cast<const V&>(x));
    Scalar t = Scalar(0);
    const Scalar inv_dt = Scalar(1) / dt;
    for (std::size_t k = 0; k < n_steps; ++k) {
        const Eigen::Index kk = static_cast<Eigen::Index>(k);
        rate << dv_b.row(kk).transpose() * inv_dt, dtheta_b.row(kk).transpose() * inv_dt;
        const Scalar h = static_cast<Scalar>(k + 1) * dt - t;
        x = rk4_step(rhs, t, x, h);
        t = t + h;
        observer(k + 1, t, static_cast<const V&>(x));
    }
}

}  // namespace allanins::detail
