#pragma once
// Gaussian white rate noise for the C++ tests: n samples of unit variance about a mean (0.3 by default,
// so that a statistic that forgot to remove the mean would show it), from std::mt19937_64 seeded with
// @p seed (the same record on every platform's standard library for the engine; the normal
// distribution's algorithm is the library's, so a test compares within a run, never to stored values).
#include <Eigen/Core>

#include <cstdint>
#include <random>

namespace allanins_test {

inline Eigen::VectorXd white_rates(Eigen::Index n, std::uint64_t seed, double mean = 0.3) {
    std::mt19937_64 gen(seed);
    std::normal_distribution<double> g;
    Eigen::VectorXd y(n);
    for (auto& v : y) v = mean + g(gen);
    return y;
}

}  // namespace allanins_test
