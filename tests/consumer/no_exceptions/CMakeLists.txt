# A simulator built without exceptions (-fno-exceptions) fits a record's noise and drives the step-wise
# propagator through its non-throwing entry points (try_step, try_update) and an error handler,
# header-only.
cmake_minimum_required(VERSION 3.21)
project(allanins_consumer_no_exceptions LANGUAGES CXX)
find_package(allanins CONFIG REQUIRED)
add_executable(consumer main.cpp fit.cpp)
# -O1 after the Release build type's -O3: what this build proves is the paths without exceptions, and the
# error model as headers only compiles in about 30 CPU s at -O1 against 47 at -O3
target_compile_options(consumer PRIVATE -fno-exceptions -O1)
target_link_libraries(consumer PRIVATE allanins::header_only)
