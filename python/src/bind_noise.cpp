// Bindings of the confidence intervals (confidence.hpp), the noise-coefficient fit and slope reading
// (noise_fit.hpp) and the unit table (units.hpp). The Python layer (allanins/allan.py, noise.py,
// units.py) normalises the arguments; the data array is read in place (C-ordered N x C).
#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cstdint>
#include <string>
#include <vector>

#include "allanins/confidence.hpp"
#include "allanins/noise_fit.hpp"
#include "allanins/units.hpp"
#include "bind_common.hpp"

namespace py = pybind11;

namespace allanins::python {
namespace {

AllanResult make_result(const std::string& stat, const std::vector<std::int64_t>& m, double tau0, std::int64_t n_phase,
                        const Eigen::Ref<const Eigen::MatrixXd>& dev) {
    ALLANINS_CHECK(static_cast<Eigen::Index>(m.size()) == dev.rows(), "m has ", m.size(), " entries, dev ",
                   dev.rows(), " rows");
    AllanResult r;
    r.statistic = parse_statistic(stat);
    r.tau0 = tau0;
    r.n_phase = n_phase;
    r.m = m;
    r.taus.resize(dev.rows());
    for (Eigen::Index k = 0; k < dev.rows(); ++k) r.taus[k] = static_cast<double>(m[static_cast<std::size_t>(k)]) * tau0;
    r.dev = dev;
    r.n.resize(dev.rows(), dev.cols());
    for (Eigen::Index k = 0; k < dev.rows(); ++k)
        r.n.row(k).setConstant(number_of_terms(r.statistic, n_phase, m[static_cast<std::size_t>(k)]));
    return r;
}

template <typename Scalar>
py::tuple run_confidence(const std::string& stat, const Eigen::Ref<const RowMatrix<Scalar>>& data, double rate,
                         const std::string& data_type, const std::vector<std::int64_t>& m,
                         const Eigen::Ref<const Eigen::MatrixXd>& dev, double cl) {
    ConfidenceResult ci;
    {
        py::gil_scoped_release release;
        ALLANINS_CHECK(std::isfinite(rate) && rate > 0.0, "the sample rate must be positive and finite, got ", rate, " Hz");
        const DataType t = parse_data_type(data_type);
        const std::int64_t nx = t == DataType::phase ? data.rows() : data.rows() + 1;
        const AllanResult r = make_result(stat, m, 1.0 / rate, nx, dev);
        ci = confidence(r, data, t, cl);
    }
    return py::make_tuple(ci.edf, ci.dev_lo, ci.dev_hi, ci.alpha);
}

py::tuple pack(const NoiseCoefficients& c) {
    return py::make_tuple(c.value, c.sigma, c.resolved, c.squared, c.squared_sd);
}

}  // namespace

void bind_noise(py::module_& m) {
    const char* cdoc =
        "confidence(statistic, data, rate, data_type, m, dev, cl) -> (edf, dev_lo, dev_hi, alpha)\n\n"
        "Low-level entry point; use the confidence= keyword of allanins.oadev() and friends.";
    m.def("confidence", &run_confidence<double>, py::arg("statistic"), py::arg("data").noconvert(), py::arg("rate"),
          py::arg("data_type"), py::arg("m"), py::arg("dev"), py::arg("cl"), cdoc);
    m.def("confidence", &run_confidence<float>, py::arg("statistic"), py::arg("data").noconvert(), py::arg("rate"),
          py::arg("data_type"), py::arg("m"), py::arg("dev"), py::arg("cl"), cdoc);
    m.def(
        "edf",
        [](const std::string& stat, int alpha, std::int64_t mm, std::int64_t n_phase) {
            return edf(parse_statistic(stat), alpha, mm, n_phase);
        },
        py::arg("statistic"), py::arg("alpha"), py::arg("m"), py::arg("n_phase"),
        "Greenhall-Riley equivalent degrees of freedom for noise type alpha at averaging factor m.");
    m.def("chi2_quantile", &detail::chi2_quantile, py::arg("p"), py::arg("nu"),
          "p-quantile of the chi-squared distribution with nu degrees of freedom.");
    m.def(
        "fit_noise",
        [](const std::string& stat, const std::vector<std::int64_t>& mm, double tau0, std::int64_t n_phase,
           const Eigen::Ref<const Eigen::MatrixXd>& dev, const Eigen::Ref<const Eigen::MatrixXd>& edf_,
           const Eigen::Ref<const Eigen::MatrixXi>& alpha, double tau_min, double tau_max) {
            const AllanResult r = make_result(stat, mm, tau0, n_phase, dev);
            ConfidenceResult ci;
            ci.edf = edf_;
            ci.alpha = alpha;
            NoiseFitOptions opt;
            opt.tau_min = tau_min;
            opt.tau_max = tau_max;
            return pack(fit_noise(r, ci, opt));
        },
        py::arg("statistic"), py::arg("m"), py::arg("tau0"), py::arg("n_phase"), py::arg("dev"), py::arg("edf"),
        py::arg("alpha"), py::arg("tau_min"), py::arg("tau_max"),
        "Low-level: -> (value, sigma, resolved, squared, squared_sd), each C x 5 (Q, N, B, K, R).");
    m.def(
        "read_slopes",
        [](const std::string& stat, const std::vector<std::int64_t>& mm, double tau0, std::int64_t n_phase,
           const Eigen::Ref<const Eigen::MatrixXd>& dev, const Eigen::Ref<const Eigen::MatrixXd>& edf_, double min_edf) {
            const AllanResult r = make_result(stat, mm, tau0, n_phase, dev);
            ConfidenceResult ci;
            ci.edf = edf_;
            return pack(read_slopes(r, ci, min_edf));
        },
        py::arg("statistic"), py::arg("m"), py::arg("tau0"), py::arg("n_phase"), py::arg("dev"), py::arg("edf"),
        py::arg("min_edf"),
        "Low-level: -> (value, sigma, resolved, squared, squared_sd), each C x 5 (Q, N, B, K, R).");
    m.def(
        "engineering_unit",
        [](const std::string& sensor, int term) {
            ALLANINS_CHECK(sensor == "gyro" || sensor == "accel", "sensor must be 'gyro' or 'accel', got '", sensor, "'");
            ALLANINS_CHECK(term >= 0 && term < kNoiseTerms, "term index must be 0..4 (Q, N, B, K, R), got ", term);
            const auto u = units::engineering_unit(sensor == "gyro" ? Sensor::gyro : Sensor::accel,
                                                   static_cast<NoiseTerm>(term));
            return py::make_tuple(std::string(u.name), std::string(u.si), u.to_si);
        },
        py::arg("sensor"), py::arg("term"),
        "(name, SI unit, SI value of one engineering unit) for a gyro or accel coefficient (0..4 = Q, N, B, K, R).");
}

}  // namespace allanins::python
