cmake_minimum_required(VERSION 3.21)
project(allanins_consumer_spectral LANGUAGES CXX)
# A consumer of the compiled FFTW part, built with the compiler's default flags (no -march=native),
# whatever the flags the library itself was built with.
find_package(allanins CONFIG REQUIRED)
if(NOT TARGET allanins::spectral)
    message(FATAL_ERROR "the installed allanins has no allanins::spectral")
endif()
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE allanins::spectral)
