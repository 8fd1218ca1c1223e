#pragma once
/// @file
/// @brief The two ways of using the library (as fmt and spdlog offer them).
///
/// - Compiled (the default, CMake target allanins::allanins): the fit, the confidence machinery, the
///   Allan sweeps and the error model's kernels for double and float are compiled once into
///   liballanins; the headers declare them (the templates through `extern template`), so a translation
///   unit that includes allanins does not compile them again.
/// - Header-only (define ALLANINS_HEADER_ONLY, or link allanins::header_only, or configure with
///   -DALLANINS_HEADER_ONLY=ON): every definition is in the headers, nothing to link but Eigen; each
///   translation unit that calls the heavy functions pays for compiling them.
///
/// In the compiled mode the library and the program must agree on Eigen's alignment (it sets the layout
/// of fixed-size matrices and how Eigen allocates on the heap, e.g. -mavx raises it to 32 bytes): a
/// program built with other vector flags than the library fails to link, naming
/// allanins::abi::eigen_align_<heap>_<static>, instead of corrupting memory at run time. Build the library
/// with the program's flags, or use the header-only mode.

#include <Eigen/Core>

#if defined(ALLANINS_HEADER_ONLY)
#define ALLANINS_INLINE inline
#else
#define ALLANINS_INLINE
#endif

#define ALLANINS_ABI_CAT2(a, b, c) a##b##_##c
#define ALLANINS_ABI_CAT(a, b, c) ALLANINS_ABI_CAT2(a, b, c)
/// The name of the symbol that records the Eigen alignment the library was compiled with.
#define ALLANINS_ABI_SYMBOL ALLANINS_ABI_CAT(eigen_align_, EIGEN_MAX_ALIGN_BYTES, EIGEN_MAX_STATIC_ALIGN_BYTES)

#if !defined(ALLANINS_HEADER_ONLY)
namespace allanins::abi {
/// Defined by liballanins for the alignment it was compiled with (src/abi.cpp).
extern const int ALLANINS_ABI_SYMBOL;
#if defined(__GNUC__)
/// Every translation unit that includes allanins refers to the symbol, so that a mismatch cannot link.
[[gnu::used]] static const int* const abi_check = &ALLANINS_ABI_SYMBOL;
#endif
}  // namespace allanins::abi
#endif
