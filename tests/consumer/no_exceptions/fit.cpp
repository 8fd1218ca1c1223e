// The noise fit, as headers only without exceptions: white rate noise of a known density, fitted.
#include <cmath>
#include <cstdio>

#include "allanins/noise_fit.hpp"
#include "../../cpp/white_rates.hpp"

#if ALLANINS_HAS_EXCEPTIONS
#error "this consumer must be compiled with -fno-exceptions"
#endif

// 0 when the fitted white-noise coefficient N of 1000 s of white rate noise at 100 Hz, sigma 0.01 rad/s
// (N = sigma / sqrt(rate) = 1e-3 rad/sqrt(s)), is within 5 % of the truth (its own sd is about 1 %)
int fit_without_exceptions() {
    const double rate = 100.0, sigma = 0.01;
    const Eigen::VectorXd y = sigma * allanins_test::white_rates(100'000, 7, 0.0);
    const auto r = allanins::deviation_with_confidence(allanins::Statistic::oadev, y, rate);
    const allanins::NoiseCoefficients f = allanins::fit_noise(r);
    const double n = f.value(0, 1), truth = sigma / std::sqrt(rate);
    std::printf("fitted N: %.4g rad/sqrt(s), truth %.4g\n", n, truth);
    return std::abs(n / truth - 1.0) < 0.05 ? 0 : 1;
}
