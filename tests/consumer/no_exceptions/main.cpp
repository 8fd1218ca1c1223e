// Built with -fno-exceptions: the noise fit of a white record (fit.cpp, a second unit of the same headers),
// then 10 minutes of a GNSS-aided INS along a rhumb line with try_step and try_update, the statuses of
// bad input, then a bad step through step(), which must reach the error handler (the handler of a build
// without exceptions must not return: it exits).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "allanins/aided.hpp"

#if ALLANINS_HAS_EXCEPTIONS
#error "this consumer must be compiled with -fno-exceptions"
#endif

int fit_without_exceptions();  // fit.cpp

namespace {
void on_error(const char* message) {
    if (std::strstr(message, "dt must be finite and > 0 s, got -1") != nullptr) {
        std::printf("error handler: %s\n", message);
        std::exit(0);
    }
    std::printf("unexpected message: %s\n", message);
    std::exit(3);
}
}  // namespace

int main() {
    using namespace allanins;
    if (fit_without_exceptions() != 0) return 1;
    ModelOptions<double> mo;
    mo.model = ErrorModel::local_level;
    mo.vertical = VerticalChannel::held;
    SensorErrorsd s;
    s.accel_bias.setConstant(1e-2);
    s.gyro_bias.setConstant(1e-5);
    s.accel_vrw.setConstant(1e-3);
    s.gyro_arw.setConstant(1e-5);
    ErrorPropagatord p(s, mo);
    const auto tr = NavigationTrajectoryd::rhumb_line(700, 55, 37, 1000, 100, 90, 1);
    const Eigen::Vector3d lever(1.0, 0.0, -0.5);
    for (int k = 0; k < 6000; ++k) {
        if (p.try_step(0.1, tr.nav_sample((k + 0.5) * 0.1)) != StepStatus::ok) return 1;
        if ((k + 1) % 10 == 0 && try_update(p, gnss_position(p, tr.nav_sample((k + 1) * 0.1), lever, 3.0, true)) != StepStatus::ok)
            return 1;
    }
    const double sd_n = p.sigma()(position_block);
    std::printf("aided north 1-sigma after 600 s: %.3f m\n", sd_n);
    if (!(sd_n > 0.3 && sd_n < 3.0)) return 1;  // below the fixes' 3 m, above zero
    const auto smp = tr.nav_sample(600);
    if (p.try_step(-1.0, smp) != StepStatus::invalid_dt) return 1;
    if (p.try_step(0.1, TrajectorySample<double>{Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()}) !=
        StepStatus::wrong_sample)
        return 1;
    set_error_handler(&on_error);
    p.step(-1.0, smp);
    std::printf("step(-1) returned\n");
    return 2;
}
