// A user's translation unit: one call each to deviation_with_confidence, fit_noise and propagate (the
// article's scenario, envelope mode).
#include <allanins/allanins.hpp>

#include <cstdio>

int main() {
    using namespace allanins;
    Eigen::MatrixXd rate = Eigen::MatrixXd::Random(100000, 3);
    const DeviationWithConfidence d = deviation_with_confidence(Statistic::oadev, rate, 100.0);
    const NoiseCoefficients k = fit_noise(d.result, d.confidence);

    const PaperTrajectoryd trajectory;
    PropagationOptionsd opt;
    opt.t_end = 600.0;
    opt.dt = 0.01;
    const Propagationd p = propagate(trajectory, paper_sensor_errors<double>(), opt, PropagationMode::envelope);
    std::printf("%g %g %g\n", d.result.dev(0, 0), k.value(0, 1), p.at(600.0)(position_block));
    return 0;
}
