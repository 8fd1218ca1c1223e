// Synthesizes white rate noise with the installed allanins::spectral and reads its level back with the
// header-only Allan core: sigma(tau) * sqrt(tau) must return N.
#include <allanins/allanins.hpp>
#include <allanins/spectral.hpp>

#include <cmath>
#include <cstdio>

int main() {
    allanins::NoiseSpec spec;
    spec.N = 1e-3;  // rad/sqrt(s)
    const Eigen::MatrixXd y = allanins::synthesize(200000, 100.0, {spec, spec}, 7);
    const auto r = allanins::oadev(y, 100.0, allanins::DataType::rate, allanins::TauSpec::list({1.0}));
    const double n0 = r.dev(0, 0), n1 = r.dev(0, 1);
    std::printf("N read back: %.5g and %.5g rad/sqrt(s) (synthesized 1e-3)\n", n0, n1);
    return std::abs(n0 / 1e-3 - 1) < 0.05 && std::abs(n1 / 1e-3 - 1) < 0.05 ? 0 : 1;
}
