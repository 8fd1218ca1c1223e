#pragma once
// Declarations shared by the bind_<concept>.cpp files of the _core module.
#include <pybind11/pybind11.h>

#include <Eigen/Core>

#include <string>

#include "allanins/allan.hpp"
#include "allanins/errors.hpp"

namespace allanins::python {

/// Row-major dynamic matrices: a C-ordered N x C numpy array maps onto them without a copy.
template <typename Scalar>
using RowMatrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// The statistic named @p s ("oadev", ...), as the Python layer passes it.
inline Statistic parse_statistic(const std::string& s) {
    for (Statistic st : {Statistic::adev, Statistic::oadev, Statistic::mdev, Statistic::tdev, Statistic::hdev,
                         Statistic::ohdev})
        if (s == name(st)) return st;
    detail::throw_invalid("unknown statistic '", s, "'");
}

/// The data type named @p s ("rate", "increment" or "phase").
inline DataType parse_data_type(const std::string& s) {
    if (s == "rate") return DataType::rate;
    if (s == "increment") return DataType::increment;
    if (s == "phase") return DataType::phase;
    detail::throw_invalid("data_type must be 'rate', 'increment' or 'phase', got '", s, "'");
}

void bind_results(pybind11::module_& m);
void bind_allan(pybind11::module_& m);
void bind_noise(pybind11::module_& m);
void bind_error_model(pybind11::module_& m);
#ifdef ALLANINS_HAVE_SPECTRAL
void bind_spectral(pybind11::module_& m);
#endif

}  // namespace allanins::python
