#pragma once
/// @file
/// @brief The error budget (each source's own contribution; the model is linear in the sources) and
/// the allowance (the inverse question: by how much may each source grow for a position-error limit).
/// Both are derived from propagate (propagation.hpp), so they follow the chosen error model.

#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

#include <Eigen/Core>

#include "allanins/config.hpp"
#include "allanins/errors.hpp"
#include "allanins/propagation.hpp"
#include "allanins/sensor_errors.hpp"
#include "allanins/trajectory.hpp"

namespace allanins {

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

/// @name Double and float aliases
/// @{
using ErrorBudgetd = ErrorBudget<double>;
using ErrorBudgetf = ErrorBudget<float>;
using ErrorAllowanced = ErrorAllowance<double>;
using ErrorAllowancef = ErrorAllowance<float>;
/// @}

/// The instances compiled into liballanins, for double and float (src/error_model_double.cpp,
/// src/error_model_float.cpp).
#define ALLANINS_ERROR_BUDGET_INSTANCES(X, S)                                                                  \
    X ErrorBudget<S> error_budget<S>(const Trajectory<S>&, const SensorErrors<S>&, const PropagationOptions<S>&, \
                                     PropagationMode, const Eigen::Ref<const Eigen::Matrix<S, Eigen::Dynamic, 1>>&); \
    X ErrorAllowance<S> error_allowance<S>(const Trajectory<S>&, const SensorErrors<S>&,                        \
                                           const PropagationOptions<S>&, PropagationMode, S, S,                  \
                                           const Eigen::Matrix<S, 3, 1>&);
#if !defined(ALLANINS_HEADER_ONLY)
ALLANINS_ERROR_BUDGET_INSTANCES(extern template, double)
ALLANINS_ERROR_BUDGET_INSTANCES(extern template, float)
#endif

}  // namespace allanins
