# The article's scenario as a C++ user writes it: the installed allanins package, found by CMake.
#   cmake -S examples/paper_scenario -B build-example -DCMAKE_PREFIX_PATH=<allanins install prefix>
#   cmake --build build-example && build-example/paper_scenario
cmake_minimum_required(VERSION 3.21)
project(allanins_paper_scenario LANGUAGES CXX)

find_package(allanins CONFIG REQUIRED)

add_executable(paper_scenario main.cpp)
target_link_libraries(paper_scenario PRIVATE allanins::allanins)
