find_package(benchmark REQUIRED)

# Every bench/bench_<concept>.cpp is its own Google Benchmark program; bench_spectral*.cpp ones also
# link the compiled FFTW part and are skipped when it is not built.
file(GLOB _allanins_bench_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp")
foreach(_src IN LISTS _allanins_bench_sources)
    get_filename_component(_name "${_src}" NAME_WE)
    if(_name MATCHES "^bench_(spectral|synth|psd)" AND NOT TARGET allanins::spectral)
        continue()
    endif()
    add_executable(${_name} "${_src}")
    target_link_libraries(${_name} PRIVATE allanins::allanins allanins_build_flags benchmark::benchmark_main)
    if(_name MATCHES "^bench_(spectral|synth|psd)")
        target_link_libraries(${_name} PRIVATE allanins::spectral)
    endif()
endforeach()
