#pragma once
/// @file
/// @brief Fixed-step classic fourth-order Runge-Kutta integration, generic over the state type.
///
/// Design note. The integrator knows nothing about the INS model: it takes a right-hand side
/// `rhs(t, x) -> dx/dt` and a state type that supports `x + h * k` (plain floating-point scalars,
/// fixed-size or dynamic Eigen vectors and matrices all do). Each step evaluates the right-hand side
/// four times (Butcher tableau 0 | 1/2 1/2 | 1/2 0 1/2 | 1 0 0 1, weights 1/6 1/3 1/3 1/6); the
/// global error is O(h^4) for a right-hand side with four continuous derivatives.

#include <cmath>
#include <cstddef>
#include <type_traits>
#include <utility>

#include "allanins/errors.hpp"

/// Forces inlining of the RK4 step into its caller's loop: in a translation unit with many
/// instantiations the compiler's inlining budget otherwise runs out and the step becomes a call with
/// its state spilled to memory (about 3x slower on the error model).
#if defined(__GNUC__) || defined(__clang__)
#define ALLANINS_RK4_INLINE inline __attribute__((always_inline))
#elif defined(_MSC_VER)
#define ALLANINS_RK4_INLINE __forceinline
#else
#define ALLANINS_RK4_INLINE inline
#endif

namespace allanins {

namespace detail {
/// Evaluates an expression into a concrete State (Eigen expressions are lazy; scalars pass through).
template <typename State, typename Expr>
ALLANINS_RK4_INLINE State rk4_eval(Expr&& e) {
    return State(std::forward<Expr>(e));
}
}  // namespace detail

/// @brief One classic RK4 step from (t, x) to t + h.
/// @tparam State  state type: a floating-point scalar or an Eigen dense object (fixed or dynamic size).
/// @tparam Scalar floating-point type of t and h (the same unit, e.g. seconds).
/// @param rhs callable `rhs(Scalar t, const State& x)` returning dx/dt (convertible to State).
/// @param t   time at the start of the step.
/// @param x   state at t.
/// @param h   step (may be negative to integrate backwards).
/// @return    the state at t + h, with a local error O(h^5).
template <typename State, typename Scalar, typename Rhs>
ALLANINS_RK4_INLINE State rk4_step(Rhs&& rhs, Scalar t, const State& x, Scalar h) {
    static_assert(std::is_floating_point_v<Scalar>, "rk4_step: Scalar must be a floating-point type");
    const Scalar half = h / Scalar(2);
    const State k1 = detail::rk4_eval<State>(rhs(t, x));
    const State k2 = detail::rk4_eval<State>(rhs(t + half, detail::rk4_eval<State>(x + half * k1)));
    const State k3 = detail::rk4_eval<State>(rhs(t + half, detail::rk4_eval<State>(x + half * k2)));
    const State k4 = detail::rk4_eval<State>(rhs(t + h, detail::rk4_eval<State>(x + h * k3)));
    return detail::rk4_eval<State>(x + (h / Scalar(6)) * (k1 + Scalar(2) * (k2 + k3) + k4));
}

/// @brief Integrates n_steps fixed RK4 steps of size h from (t0, x0), calling an observer at every
/// grid point (including the start).
/// @param rhs      callable `rhs(Scalar t, const State& x)` returning dx/dt.
/// @param t0       start time.
/// @param x0       state at t0.
/// @param h        step, finite and non-zero.
/// @param n_steps  number of steps; the end time is t0 + n_steps * h (computed as t0 + k * h, not by
///                 repeated addition, so the grid does not drift).
/// @param observer callable `observer(std::size_t k, Scalar t_k, const State& x_k)`, k = 0..n_steps.
/// @return the state at t0 + n_steps * h.
/// @throws allanins::invalid_argument if h is zero or not finite, or t0 is not finite.
template <typename State, typename Scalar, typename Rhs, typename Observer>
inline State rk4_integrate(Rhs&& rhs, Scalar t0, State x0, Scalar h, std::size_t n_steps,
                           Observer&& observer) {
    static_assert(std::is_floating_point_v<Scalar>, "rk4_integrate: Scalar must be a floating-point type");
    ALLANINS_CHECK(std::isfinite(h) && h != Scalar(0), "rk4_integrate: step h must be finite and non-zero, got ", h);
    ALLANINS_CHECK(std::isfinite(t0), "rk4_integrate: start time t0 must be finite, got ", t0);
    State x = std::move(x0);
    observer(std::size_t(0), t0, static_cast<const State&>(x));
    for (std::size_t k = 0; k < n_steps; ++k) {
        const Scalar t = t0 + static_cast<Scalar>(k) * h;
        x = rk4_step(rhs, t, x, h);
        observer(k + 1, t0 + static_cast<Scalar>(k + 1) * h, static_cast<const State&>(x));
    }
    return x;
}

/// @brief As rk4_integrate with an observer, returning only the final state.
template <typename State, typename Scalar, typename Rhs>
inline State rk4_integrate(Rhs&& rhs, Scalar t0, State x0, Scalar h, std::size_t n_steps) {
    return rk4_integrate(std::forward<Rhs>(rhs), t0, std::move(x0), h, n_steps,
                         [](std::size_t, Scalar, const State&) {});
}

}  // namespace allanins
