// Baseline: what a translation unit pays for Eigen alone (one small fixed-size inverse).
#include <Eigen/Dense>

#include <cstdio>

int main() {
    Eigen::Matrix3d a;
    a << 4, 1, 0, 1, 3, 1, 0, 1, 2;
    const Eigen::Matrix3d inv = a.inverse();
    std::printf("%g\n", inv(0, 0));
    return 0;
}
