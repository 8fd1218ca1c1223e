#pragma once
// Inner loops of the Allan-family statistics over a normalised phase record u (see allan.hpp):
// u[k] is the integrated rate in units of rate * tau0, so a difference of u divided by m is an average
// rate over m samples. Each kernel returns a sum of squares over the n terms of one averaging factor m;
// the caller normalises. All arithmetic is double whatever the input type.

#include <Eigen/Core>

#include <cstdint>

namespace allanins::detail {

using Index = Eigen::Index;

/// sum_{i<n} (u[i+2m] - 2u[i+m] + u[i])^2 with i stepping by @p stride; n terms.
inline double sum_sq_diff2(const double* u, Index n, Index m, Index stride) {
    if (stride == 1) {
        Eigen::Map<const Eigen::VectorXd> a(u, n), b(u + m, n), c(u + 2 * m, n);
        return (c - 2.0 * b + a).squaredNorm();
    }
    using Strided = Eigen::Map<const Eigen::VectorXd, 0, Eigen::InnerStride<>>;
    Strided a(u, n, Eigen::InnerStride<>(stride)), b(u + m, n, Eigen::InnerStride<>(stride)),
        c(u + 2 * m, n, Eigen::InnerStride<>(stride));
    return (c - 2.0 * b + a).squaredNorm();
}

/// sum_{i<n} (u[i+3m] - 3u[i+2m] + 3u[i+m] - u[i])^2 with i stepping by @p stride; n terms.
inline double sum_sq_diff3(const double* u, Index n, Index m, Index stride) {
    if (stride == 1) {
        Eigen::Map<const Eigen::VectorXd> a(u, n), b(u + m, n), c(u + 2 * m, n), d(u + 3 * m, n);
        return (d - 3.0 * c + 3.0 * b - a).squaredNorm();
    }
    using Strided = Eigen::Map<const Eigen::VectorXd, 0, Eigen::InnerStride<>>;
    Strided a(u, n, Eigen::InnerStride<>(stride)), b(u + m, n, Eigen::InnerStride<>(stride)),
        c(u + 2 * m, n, Eigen::InnerStride<>(stride)), d(u + 3 * m, n, Eigen::InnerStride<>(stride));
    return (d - 3.0 * c + 3.0 * b - a).squaredNorm();
}

/// Modified Allan: sum_{j<n} s_j^2 with s_j = sum_{i=j}^{j+m-1} (u[i+2m] - 2u[i+m] + u[i]),
/// n = Nx - 3m + 1. s_j is kept as a running window sum with Kahan compensation, so the rounding error
/// stays at a few ulps of s instead of growing with the record length.
inline double sum_sq_mod(const double* u, Index nx, Index m) {
    const Index n = nx - 3 * m + 1;
    auto d2 = [u, m](Index i) { return u[i + 2 * m] - 2.0 * u[i + m] + u[i]; };
    double s = 0.0, c = 0.0;
    for (Index i = 0; i < m; ++i) {
        const double y = d2(i) - c;
        const double t = s + y;
        c = (t - s) - y;
        s = t;
    }
    double acc = s * s;
    for (Index j = 1; j < n; ++j) {
        const double y = (d2(j + m - 1) - d2(j - 1)) - c;
        const double t = s + y;
        c = (t - s) - y;
        s = t;
        acc += s * s;
    }
    return acc;
}

}  // namespace allanins::detail
