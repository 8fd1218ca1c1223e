// A tiny program that uses allanins as a consumer would: the NBS 10-point set's overlapping Allan
// deviation at tau = 1 s and 2 s against the published values (NIST SP 1065). Through the umbrella header,
// or with ALLANINS_CONSUMER_ALLAN_ONLY through the two it needs (the header-only build through
// add_subdirectory: as headers only the umbrella costs about 25 CPU s to compile, which the find_package
// header-only test already spends).
#if defined(ALLANINS_CONSUMER_ALLAN_ONLY)
#include <allanins/allan.hpp>
#include <allanins/version.hpp>
#else
#include <allanins/allanins.hpp>
#endif

#include <cmath>
#include <cstdio>

int main() {
    Eigen::VectorXd y(9);
    y << 892, 809, 823, 798, 671, 644, 883, 903, 677;
    const auto r = allanins::oadev(y, 1.0, allanins::DataType::rate, allanins::TauSpec::list({1.0, 2.0}));
    std::printf("allanins %s: oadev(1 s) = %.7g, oadev(2 s) = %.7g\n", ALLANINS_VERSION_STRING, r.dev(0, 0),
                r.dev(1, 0));
    const bool ok = std::abs(r.dev(0, 0) - 91.22945) < 5e-5 && std::abs(r.dev(1, 0) - 85.95287) < 5e-5;
    return ok ? 0 : 1;
}
