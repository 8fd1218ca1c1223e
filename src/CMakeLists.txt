# allanins::spectral: the compiled part (noise synthesis, Welch PSD) over FFTW3.
# FFTW is GPL; the target is optional (ALLANINS_WITH_FFTW) and the header-only core never needs it.
find_package(PkgConfig REQUIRED)
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)

add_library(allanins_spectral
    fftw_backend.cpp
    synthesis.cpp
    psd.cpp)
add_library(allanins::spectral ALIAS allanins_spectral)
target_link_libraries(allanins_spectral
    PUBLIC allanins::allanins
    PRIVATE PkgConfig::FFTW3 $<BUILD_INTERFACE:allanins_build_flags>)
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
