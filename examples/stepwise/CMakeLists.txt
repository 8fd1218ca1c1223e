# A simulation loop driving the step-wise error propagator, built against the installed allanins.
#   cmake -S examples/stepwise -B build-stepwise -DCMAKE_PREFIX_PATH=<allanins install prefix>
#   cmake --build build-stepwise && build-stepwise/stepwise
cmake_minimum_required(VERSION 3.21)
project(allanins_stepwise LANGUAGES CXX)

find_package(allanins CONFIG REQUIRED)
# allanins::allanins is the compiled library; -DALLANINS_HEADER_ONLY=ON uses the header-only form instead.
option(ALLANINS_HEADER_ONLY "Use allanins::header_only instead of the compiled allanins::allanins" OFF)
if(ALLANINS_HEADER_ONLY)
    set(ALLANINS_TARGET allanins::header_only)
else()
    set(ALLANINS_TARGET allanins::allanins)
endif()

add_executable(stepwise main.cpp)
target_link_libraries(stepwise PRIVATE ${ALLANINS_TARGET})
