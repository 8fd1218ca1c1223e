# allanins::spectral: the compiled part (noise synthesis, Welch PSD) over FFTW3.
# FFTW is GPL; the target is optional (ALLANINS_WITH_FFTW) and the header-only core never needs it.
#
# The library is compiled for the generic target of the toolchain, never with allanins_build_flags
# (-march=native, OpenMP): it is installed and linked into programs built with other flags. Its
# interface passes no Eigen heap objects across the compiled boundary (see spectral.hpp), so a user
# compiled with AVX and a library compiled without (or the reverse) agree on every allocation.
find_package(PkgConfig REQUIRED)
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)
find_package(Threads REQUIRED)

add_library(allanins_spectral
    fftw_backend.cpp
    synthesis.cpp
    psd.cpp)
add_library(allanins::spectral ALIAS allanins_spectral)
target_link_libraries(allanins_spectral
    PUBLIC allanins::allanins
    PRIVATE PkgConfig::FFTW3 $<BUILD_INTERFACE:Threads::Threads>)
# Installed static library: its users need the thread library too (nothing with glibc >= 2.34).
if(CMAKE_THREAD_LIBS_INIT)
    target_link_libraries(allanins_spectral INTERFACE $<INSTALL_INTERFACE:${CMAKE_THREAD_LIBS_INIT}>)
endif()
target_compile_options(allanins_spectral PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic>)
set_target_properties(allanins_spectral PROPERTIES
    EXPORT_NAME spectral
    OUTPUT_NAME allanins_spectral
    POSITION_INDEPENDENT_CODE ON)

if(ALLANINS_INSTALL)
    install(TARGETS allanins_spectral EXPORT allaninsSpectralTargets
            ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
            LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
            RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
    install(EXPORT allaninsSpectralTargets NAMESPACE allanins::
            DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/allanins)
endif()
