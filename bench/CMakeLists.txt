find_package(benchmark REQUIRED)

# Every bench/bench_<concept>.cpp is its own Google Benchmark program.
file(GLOB _allanins_bench_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp")
foreach(_src IN LISTS _allanins_bench_sources)
    get_filename_component(_name "${_src}" NAME_WE)
    add_executable(${_name} "${_src}")
    target_link_libraries(${_name} PRIVATE allanins::allanins allanins_build_flags benchmark::benchmark_main)
endforeach()
