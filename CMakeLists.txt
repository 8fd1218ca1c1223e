cmake_minimum_required(VERSION 3.21)

# The version is written once, in version.hpp.
file(STRINGS "${CMAKE_CURRENT_SOURCE_DIR}/include/allanins/version.hpp" _allanins_version_line
     REGEX "^#define ALLANINS_VERSION_STRING \"[^\"]+\"")
string(REGEX REPLACE ".*\"([^\"]+)\".*" "\\1" _allanins_version "${_allanins_version_line}")

project(allanins VERSION ${_allanins_version} LANGUAGES CXX
        DESCRIPTION "Allan deviation, IMU noise coefficients and strapdown INS error propagation")

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

option(ALLANINS_BUILD_TESTS "Build the C++ tests" ${PROJECT_IS_TOP_LEVEL})
option(ALLANINS_BUILD_BENCH "Build the Google Benchmark programs" OFF)
option(ALLANINS_BUILD_PYTHON "Build the Python extension module (set by scikit-build-core)" OFF)
option(ALLANINS_WITH_FFTW "Build allanins::spectral (PSD and noise synthesis, needs FFTW3, GPL)" ON)
option(ALLANINS_NATIVE "Compile the project's own programs for this machine's CPU (-march=native)" OFF)
option(ALLANINS_OPENMP "Use OpenMP threads in the compiled core and the project's own programs" ON)
option(ALLANINS_INSTALL "Generate the install rules" ${PROJECT_IS_TOP_LEVEL})
option(ALLANINS_WERROR "Warnings are errors in this project's own targets (scripts/test.sh, CI)" OFF)
# which tests/cpp/test_<concept>.cpp programs to build, as a regular expression on their names (default
# all; scripts/test.sh builds a subset under the sanitizers, see there)
set(ALLANINS_TEST_PROGRAMS ".*" CACHE STRING "Regular expression: the C++ test programs to build (test_<concept>)")
set(ALLANINS_TEST_UNOPTIMIZED "" CACHE STRING
    "Regular expression: the C++ test programs compiled with -O0 after the other flags (none when empty)")

# the system's Eigen, else PyPI's cmeel-eigen (pip install . on a machine without libeigen3-dev)
include(${CMAKE_CURRENT_SOURCE_DIR}/cmake/allanins_eigen.cmake)

# A second compiler's check (scripts/test.sh): the test programs compiled by it and linked against the core
# that the first compiler built (a liballanins.a with the same flags), the core's own units checked by it
# with -fsyntax-only.
set(ALLANINS_PREBUILT_CORE "" CACHE FILEPATH "Link the test programs against this liballanins.a instead of compiling the core")
set(ALLANINS_PREBUILT_CORE_LIBS "" CACHE STRING "Libraries the prebuilt core needs besides Eigen (e.g. gomp)")
option(ALLANINS_HEADER_ONLY
       "allanins::allanins as headers only (defines ALLANINS_HEADER_ONLY; nothing is compiled or installed but headers)" OFF)

# ---- the core: Allan statistics, noise fit, RK4, SINS error model (Eigen only) ----
# Two forms, as fmt and spdlog offer them (see include/allanins/config.hpp):
#  - allanins::header_only: every definition in the headers (ALLANINS_HEADER_ONLY), always available;
#  - allanins::allanins: the compiled library (src/), unless ALLANINS_HEADER_ONLY=ON makes it the first.
add_library(allanins_header_only INTERFACE)
add_library(allanins::header_only ALIAS allanins_header_only)
target_include_directories(allanins_header_only INTERFACE
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(allanins_header_only INTERFACE Eigen3::Eigen)
target_compile_features(allanins_header_only INTERFACE cxx_std_17)
target_compile_definitions(allanins_header_only INTERFACE ALLANINS_HEADER_ONLY)
set_target_properties(allanins_header_only PROPERTIES EXPORT_NAME header_only)

# Flags for the programs this project builds itself (tests, benches, Python module); never exported.
add_library(allanins_build_flags INTERFACE)
# ALLANINS_WERROR adds -Werror to the same targets: never to a user's (nothing here is exported), so a newer
# compiler's new warning cannot break a consumer's build.
set(ALLANINS_WARNINGS $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic $<$<BOOL:${ALLANINS_WERROR}>:-Werror>>)
target_compile_options(allanins_build_flags INTERFACE ${ALLANINS_WARNINGS})
if(ALLANINS_NATIVE)
    target_compile_options(allanins_build_flags INTERFACE $<$<CXX_COMPILER_ID:GNU,Clang>:-march=native>)
    # GCC 12's AVX-512 intrinsic headers trip -Wmaybe-uninitialized inside Eigen's packet code (a known
    # false positive: _mm256_undefined_pd); keep the build log readable.
    target_compile_options(allanins_build_flags INTERFACE
        $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized -Wno-uninitialized>)
endif()
if(ALLANINS_OPENMP)
    find_package(OpenMP COMPONENTS CXX)
    if(OpenMP_CXX_FOUND)
        target_link_libraries(allanins_build_flags INTERFACE OpenMP::OpenMP_CXX)
    endif()
endif()

# ---- the compiled core (unless ALLANINS_HEADER_ONLY) and the spectral part (FFTW3) ----
add_subdirectory(src)

if(ALLANINS_BUILD_TESTS)
    enable_testing()
    add_subdirectory(tests)
endif()

if(ALLANINS_BUILD_BENCH)
    add_subdirectory(bench)
endif()

if(ALLANINS_BUILD_PYTHON)
    add_subdirectory(python)
endif()

# ---- install and the exported package ----
if(ALLANINS_INSTALL)
    install(TARGETS allanins allanins_header_only EXPORT allaninsTargets
            ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
            LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
            RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
    install(DIRECTORY include/allanins DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
    install(EXPORT allaninsTargets NAMESPACE allanins::
            DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/allanins)
    configure_package_config_file(cmake/allaninsConfig.cmake.in
        ${CMAKE_CURRENT_BINARY_DIR}/allaninsConfig.cmake
        INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/allanins)
    write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/allaninsConfigVersion.cmake
        COMPATIBILITY SameMinorVersion ARCH_INDEPENDENT)
    install(FILES ${CMAKE_CURRENT_BINARY_DIR}/allaninsConfig.cmake
                  ${CMAKE_CURRENT_BINARY_DIR}/allaninsConfigVersion.cmake
                  cmake/allanins_fftw3.cmake
            DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/allanins)
endif()
