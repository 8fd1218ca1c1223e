#pragma once
// Declarations shared by the bind_<concept>.cpp files of the _core module.
#include <pybind11/pybind11.h>

#include <Eigen/Core>

namespace allanins::python {

/// Row-major dynamic matrices: a C-ordered N x C numpy array maps onto them without a copy.
template <typename Scalar>
using RowMatrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

void bind_allan(pybind11::module_& m);
void bind_noise(pybind11::module_& m);
void bind_error_model(pybind11::module_& m);
#ifdef ALLANINS_HAVE_SPECTRAL
void bind_spectral(pybind11::module_& m);
#endif

}  // namespace allanins::python
