# The article's scenario as a C++ user writes it: the installed allanins package, found by CMake.
#   cmake -S examples/paper_scenario -B build-example -DCMAKE_PREFIX_PATH=<allanins install prefix>
#   cmake --build build-example && build-example/paper_scenario
cmake_minimum_required(VERSION 3.21)
project(allanins_paper_scenario LANGUAGES CXX)

find_package(allanins CONFIG REQUIRED)
# allanins::allanins is the compiled library; -DALLANINS_HEADER_ONLY=ON uses the header-only form instead.
option(ALLANINS_HEADER_ONLY "Use allanins::header_only instead of the compiled allanins::allanins" OFF)
if(ALLANINS_HEADER_ONLY)
    set(ALLANINS_TARGET allanins::header_only)
else()
    set(ALLANINS_TARGET allanins::allanins)
endif()

add_executable(paper_scenario main.cpp)
target_link_libraries(paper_scenario PRIVATE ${ALLANINS_TARGET})
