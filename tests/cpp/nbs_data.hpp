#pragma once
// The NBS test sets of NIST SP 1065, generated as published, shared by the C++ tests.
#include <Eigen/Core>

#include <cstdint>

namespace allanins_test {

/// The NBS 1000-point set: n0 = 1234567890, n_{i+1} = 16807 n_i mod 2147483647, y_i = n_i / 2147483647.
inline Eigen::VectorXd nbs1000() {
    Eigen::VectorXd y(1000);
    std::uint64_t n = 1234567890ULL;
    for (int i = 0; i < 1000; ++i) {
        y[i] = static_cast<double>(n) / 2147483647.0;
        n = (16807ULL * n) % 2147483647ULL;
    }
    return y;
}

/// The NBS 10-point set as its 9 frequency values.
inline Eigen::VectorXd nbs10_frequency() {
    Eigen::VectorXd y(9);
    y << 892, 809, 823, 798, 671, 644, 883, 903, 677;
    return y;
}

}  // namespace allanins_test
