find_package(GTest REQUIRED)
include(GoogleTest)

# Two warnings that are not about this code, kept out of the -Werror build (ALLANINS_WERROR): GCC 12's
# -Warray-bounds on Eigen's fixed-size float packet loads (the false positive that src/CMakeLists.txt
# names; the sanitizer pass checks the accesses for real), and Clang's -Wpedantic on GoogleTest's
# TYPED_TEST_SUITE called without its optional name generator. Linked after allanins_build_flags, so
# that these come after its -Wall -Wextra -Wpedantic (Clang takes the last word).
add_library(allanins_test_flags INTERFACE)
target_compile_options(allanins_test_flags INTERFACE $<$<CXX_COMPILER_ID:GNU>:-Wno-array-bounds>
                                                     $<$<CXX_COMPILER_ID:Clang>:-Wno-gnu-zero-variadic-macro-arguments>)

# Every tests/cpp/test_<concept>.cpp is its own test program (those that ALLANINS_TEST_PROGRAMS matches).
file(GLOB _allanins_test_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/cpp/test_*.cpp")
foreach(_src IN LISTS _allanins_test_sources)
    get_filename_component(_name "${_src}" NAME_WE)
    if(NOT _name MATCHES "${ALLANINS_TEST_PROGRAMS}")
        continue()
    endif()
    add_executable(${_name} "${_src}")
    target_link_libraries(${_name} PRIVATE allanins::allanins allanins_build_flags allanins_test_flags GTest::gtest_main)
    # (a build that compiles much and runs little, such as scripts/test.sh's sanitized one, names the
    #  programs whose compile costs more at -O1 than their tests gain from it)
    if(NOT ALLANINS_TEST_UNOPTIMIZED STREQUAL "" AND _name MATCHES "${ALLANINS_TEST_UNOPTIMIZED}")
        target_compile_options(${_name} PRIVATE -O0)
    endif()
    # Tests of the compiled spectral part name themselves test_spectral_*.cpp / test_synth*.cpp.
    if(_name MATCHES "^test_(spectral|synth|psd)" )
        if(TARGET allanins::spectral)
            target_link_libraries(${_name} PRIVATE allanins::spectral)
        else()
            set_target_properties(${_name} PROPERTIES EXCLUDE_FROM_ALL ON)
            continue()
        endif()
    endif()
    gtest_discover_tests(${_name} DISCOVERY_TIMEOUT 60)
    # The Allan kernels choose AVX2 / AVX-512 at run time (detail/simd.hpp); the Allan tests run again
    # with the choice capped at each lower level, so that every level is tested on one machine.
    if(_name MATCHES "^test_(allan|confidence|simd)$")
        foreach(_isa IN ITEMS baseline avx2)
            gtest_discover_tests(${_name} DISCOVERY_TIMEOUT 60 TEST_PREFIX "isa_${_isa}."
                                 PROPERTIES ENVIRONMENT "ALLANINS_ISA=${_isa}")
        endforeach()
    endif()
endforeach()

add_subdirectory(consumer)
