cmake_minimum_required(VERSION 3.21)
project(allanins_consumer_add_subdirectory LANGUAGES CXX)
# -DALLANINS_HEADER_ONLY=ON (passed on to allanins) makes allanins::allanins the header-only form.
add_subdirectory(${ALLANINS_SOURCE_DIR} allanins EXCLUDE_FROM_ALL)
add_executable(consumer ../consumer.cpp)
target_link_libraries(consumer PRIVATE allanins::allanins)
# the two headers it uses, not the umbrella (see consumer.cpp)
target_compile_definitions(consumer PRIVATE ALLANINS_CONSUMER_ALLAN_ONLY)
