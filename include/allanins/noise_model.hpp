#pragma once
/// @file
/// @brief The Allan variance of a composite sensor-noise model: the five power-law terms of IEEE Std 952
/// (Q, N, B, K, R) plus first-order Gauss-Markov processes and sinusoids.
///
/// Design note. Every term's Allan variance is linear in a non-negative weight (the squared coefficient)
/// times a basis function of tau; Gauss-Markov processes and sinusoids have one shape parameter each
/// (correlation time, frequency). For a rate record of averaging time tau (IEEE Std 952-1997 annex C,
/// Table C.1 and eq. C.19 for the sinusoid; the Gauss-Markov form is the Allan variance of the
/// exponential autocorrelation sigma^2 exp(-|t|/T), e.g. El-Sheimy, Hou and Niu, IEEE Trans. Instrum.
/// Meas. 57 (2008), eq. 16):
///   quantization       3 Q^2 / tau^2
///   white rate (ARW)   N^2 / tau
///   flicker (B)        B^2 (2 ln 2 / pi)
///   rate random walk   K^2 tau / 3
///   rate ramp          R^2 tau^2 / 2
///   Gauss-Markov       sigma^2 (T / tau)^2 (4 e^{-x} - e^{-2x} + 2 x - 3),  x = tau / T
///   sinusoid           A^2 sin^4(pi f tau) / (pi f tau)^2
/// The Gauss-Markov and sinusoid forms are those of a continuous process averaged over each sample
/// interval (the increments an IMU outputs). A Gauss-Markov process looks like rate random walk with
/// K^2 = 2 sigma^2 / T for tau << T and like white noise with N^2 = 2 sigma^2 T for tau >> T.

#include <Eigen/Core>

#include <cmath>
#include <limits>
#include <vector>

#include "allanins/errors.hpp"
#include "allanins/units.hpp"

namespace allanins {

/// Number of power-law terms (Q, N, B, K, R).
constexpr int kNoiseTerms = 5;

/// sqrt(2 ln 2 / pi) = 0.6643: the Allan deviation of unit flicker noise, and the factor between the
/// floor of an Allan-deviation curve and the bias instability B (IEEE Std 952 annex C).
inline double flicker_floor_factor() { return std::sqrt(2.0 * std::log(2.0) / units::pi); }

/// Basis function of power-law term @p j (0..4 = Q, N, B, K, R) at averaging time @p tau (s): the Allan
/// variance of a unit coefficient.
inline double noise_basis(int j, double tau) {
    switch (j) {
        case 0: return 3.0 / (tau * tau);
        case 1: return 1.0 / tau;
        case 2: return 2.0 * std::log(2.0) / units::pi;
        case 3: return tau / 3.0;
        case 4: return 0.5 * tau * tau;
        default: return std::numeric_limits<double>::quiet_NaN();
    }
}

/// Allan variance at @p tau (s) of a first-order Gauss-Markov process of unit variance and correlation
/// time @p T (s). The bracket is summed as its series for tau < T / 2, where the closed form cancels.
inline double gauss_markov_avar(double tau, double T) {
    const double x = tau / T;
    if (x < 0.5) {
        // 4 e^-x - e^-2x + 2x - 3 = sum_{n >= 3} (-1)^n (4 - 2^n) x^n / n!
        double sum = 0.0, xn = x * x * x, fact = 6.0, two_n = 8.0;
        for (int n = 3; n < 30; ++n) {
            const double term = (n % 2 == 0 ? 1.0 : -1.0) * (4.0 - two_n) * xn / fact;
            sum += term;
            if (std::abs(term) < 1e-17 * std::abs(sum)) break;
            xn *= x;
            fact *= n + 1;
            two_n *= 2.0;
        }
        return sum / (x * x);
    }
    return (4.0 * std::exp(-x) - std::exp(-2.0 * x) + 2.0 * x - 3.0) / (x * x);
}

/// Allan variance at @p tau (s) of a sinusoid of unit amplitude and frequency @p f (Hz).
inline double sinusoid_avar(double tau, double f) {
    const double u = units::pi * f * tau;
    const double s = std::sin(u);
    return s * s * s * s / (u * u);
}

/// Kind of a shaped noise component.
enum class ComponentKind { gauss_markov, sinusoid };

/// A shaped component of a channel's noise model.
struct NoiseComponent {
    ComponentKind kind = ComponentKind::gauss_markov;
    double weight = 0.0;     ///< sigma^2 (Gauss-Markov variance) or A^2 (sinusoid amplitude squared)
    double shape = 1.0;      ///< correlation time T (s) or frequency f (Hz)
    double weight_sd = 0.0;  ///< 1-sigma of weight
    double shape_sd = 0.0;   ///< 1-sigma of shape

    /// sigma (Gauss-Markov) or amplitude A (sinusoid), in the unit of the rate.
    double magnitude() const { return std::sqrt(weight); }
    /// Allan variance of the component at @p tau (s).
    double avar(double tau) const {
        return weight * (kind == ComponentKind::gauss_markov ? gauss_markov_avar(tau, shape) : sinusoid_avar(tau, shape));
    }
};

/// @brief One channel's noise model: the squared power-law coefficients and the shaped components.
struct NoiseModel {
    Eigen::Matrix<double, kNoiseTerms, 1> power = Eigen::Matrix<double, kNoiseTerms, 1>::Zero();  ///< Q^2 .. R^2
    std::vector<NoiseComponent> components;

    /// Allan variance at @p tau (s), in unit^2.
    double avar(double tau) const {
        double v = 0.0;
        for (int j = 0; j < kNoiseTerms; ++j) v += power[j] * noise_basis(j, tau);
        for (const auto& c : components) v += c.avar(tau);
        return v;
    }
    /// Allan deviation at @p tau (s).
    /// @throws invalid_argument for tau <= 0 or not finite
    double adev(double tau) const {
        ALLANINS_CHECK(std::isfinite(tau) && tau > 0.0, "tau must be positive and finite, got ", tau, " s");
        return std::sqrt(std::max(avar(tau), 0.0));
    }
};

/// Allan deviation of the five-term model with coefficients @p q (Q, N, B, K, R) at @p tau (s).
inline double noise_model_dev(const Eigen::Matrix<double, 5, 1>& q, double tau) {
    double v = 0.0;
    for (int j = 0; j < kNoiseTerms; ++j) v += q[j] * q[j] * noise_basis(j, tau);
    return std::sqrt(v);
}

}  // namespace allanins
