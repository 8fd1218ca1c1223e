# allanins::allanins, the compiled core: the non-template functions of the headers (the fit, the
# confidence machinery, the Allan sweeps) and the explicit instantiations of the heavy templates for
# double and float (the error model's kernels and classes). The headers declare them, so a user's
# translation unit does not compile them again (include/allanins/config.hpp).
#
# Compiled with the project's flags (allanins_build_flags: warnings, OpenMP, and -march=native only when
# ALLANINS_NATIVE=ON). The Allan kernels pick AVX2 / AVX-512 at run time, so the portable default loses
# no speed there. A program must use the same Eigen alignment as the library (the same vector flags):
# config.hpp turns a mismatch into a link error.
set(_allanins_core_sources abi.cpp allan.cpp confidence.cpp total.cpp segments.cpp noise_fit.cpp
    sensor_errors_from_fit.cpp propagation_double.cpp propagation_float.cpp error_model_double.cpp
    error_model_float.cpp)
if(ALLANINS_HEADER_ONLY)
    add_library(allanins INTERFACE)
    target_link_libraries(allanins INTERFACE allanins_header_only)
elseif(ALLANINS_PREBUILT_CORE)
    # the core another compiler built, for this compiler's test programs; this compiler still parses and
    # instantiates the core's units (-fsyntax-only: errors and warnings, no code)
    add_library(allanins STATIC IMPORTED GLOBAL)
    set_target_properties(allanins PROPERTIES IMPORTED_LOCATION "${ALLANINS_PREBUILT_CORE}")
    target_include_directories(allanins INTERFACE ${PROJECT_SOURCE_DIR}/include)
    target_link_libraries(allanins INTERFACE Eigen3::Eigen ${ALLANINS_PREBUILT_CORE_LIBS})
    target_compile_features(allanins INTERFACE cxx_std_17)
    # (of the error model the double units: the float ones instantiate the same templates again; and not
    # the statistics' units, allan, confidence, total, segments, noise_fit: each is its -inl header and the
    # explicit instances of its templates, which scripts/test.sh's headers-only pass under the sanitizers
    # has Clang compile in full, as its tests use them)
    set(_allanins_syntax_sources ${_allanins_core_sources})
    list(REMOVE_ITEM _allanins_syntax_sources propagation_float.cpp error_model_float.cpp allan.cpp confidence.cpp
         total.cpp segments.cpp noise_fit.cpp)
    add_library(allanins_core_syntax OBJECT ${_allanins_syntax_sources})
    target_include_directories(allanins_core_syntax PRIVATE ${PROJECT_SOURCE_DIR}/include)
    target_link_libraries(allanins_core_syntax PRIVATE Eigen3::Eigen allanins_build_flags)
    target_compile_features(allanins_core_syntax PRIVATE cxx_std_17)
    target_compile_options(allanins_core_syntax PRIVATE -fsyntax-only)
else()
    add_library(allanins STATIC ${_allanins_core_sources})
    target_include_directories(allanins PUBLIC
        $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
        $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
    target_link_libraries(allanins PUBLIC Eigen3::Eigen PRIVATE $<BUILD_INTERFACE:allanins_build_flags>)
    target_compile_features(allanins PUBLIC cxx_std_17)
    set_target_properties(allanins PROPERTIES POSITION_INDEPENDENT_CODE ON OUTPUT_NAME allanins)
    # A library built for this CPU (ALLANINS_NATIVE=ON) has this CPU's Eigen alignment: its users compile
    # for the same CPU, or they could not link (config.hpp).
    if(ALLANINS_NATIVE)
        target_compile_options(allanins PUBLIC $<$<CXX_COMPILER_ID:GNU,Clang>:-march=native>)
    endif()
    # GCC 12's -Warray-bounds misreads Eigen's fixed-size packet loads in these instantiations (a known
    # false positive of that release, inside Eigen; the sanitizer pass checks the accesses for real).
    if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
        set_source_files_properties(propagation_double.cpp propagation_float.cpp error_model_double.cpp error_model_float.cpp
                                    PROPERTIES COMPILE_OPTIONS -Wno-array-bounds)
        # and its -Wuse-after-free the free of an Eigen matrix at the end of a function (same release)
        set_source_files_properties(noise_fit.cpp PROPERTIES COMPILE_OPTIONS -Wno-use-after-free)
    endif()
    # the installed static library needs the OpenMP runtime at link time (not its compile flags)
    if(ALLANINS_OPENMP AND OpenMP_CXX_FOUND)
        target_link_libraries(allanins INTERFACE $<INSTALL_INTERFACE:$<LINK_ONLY:OpenMP::OpenMP_CXX>>)
        set(ALLANINS_LINKS_OPENMP ON PARENT_SCOPE)
    endif()
endif()
add_library(allanins::allanins ALIAS allanins)

if(NOT ALLANINS_WITH_FFTW)
    return()
endif()

# allanins::spectral: the compiled part (noise synthesis, Welch PSD) over FFTW3.
# FFTW is GPL; the target is optional (ALLANINS_WITH_FFTW) and the header-only core never needs it.
#
# The library is compiled for the generic target of the toolchain, never with allanins_build_flags
# (-march=native, OpenMP): it is installed and linked into programs built with other flags. Its
# interface passes no Eigen heap objects across the compiled boundary (see spectral.hpp), so a user
# compiled with AVX and a library compiled without (or the reverse) agree on every allocation.
set(ALLANINS_FFTW3_REQUIRED ON)
include(${PROJECT_SOURCE_DIR}/cmake/allanins_fftw3.cmake)
find_package(Threads REQUIRED)

add_library(allanins_spectral
    fftw_backend.cpp
    synthesis.cpp
    psd.cpp)
add_library(allanins::spectral ALIAS allanins_spectral)
target_link_libraries(allanins_spectral
    PUBLIC allanins::allanins
    PRIVATE allanins::fftw3 $<BUILD_INTERFACE:Threads::Threads>)
# Installed static library: its users need the thread library too (nothing with glibc >= 2.34).
if(CMAKE_THREAD_LIBS_INIT)
    target_link_libraries(allanins_spectral INTERFACE $<INSTALL_INTERFACE:${CMAKE_THREAD_LIBS_INIT}>)
endif()
target_compile_options(allanins_spectral PRIVATE ${ALLANINS_WARNINGS})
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
