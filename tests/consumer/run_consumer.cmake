# Configure, build and run a tiny consumer project; any failure fails the test.
file(REMOVE_RECURSE "${WORK_DIR}")
file(MAKE_DIRECTORY "${WORK_DIR}")

function(run)
    execute_process(COMMAND ${ARGV} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
    if(NOT rc EQUAL 0)
        message(FATAL_ERROR "command failed (${rc}): ${ARGV}\n${out}\n${err}")
    endif()
    message(STATUS "${out}")
endfunction()

if(MODE STREQUAL "find_package")
    set(prefix "${WORK_DIR}/prefix")
    run(${CMAKE_COMMAND} --install "${ALLANINS_BINARY_DIR}" --prefix "${prefix}")
    run(${CMAKE_COMMAND} -S "${CONSUMER_DIR}" -B "${WORK_DIR}/build" -G "${GENERATOR}"
        "-DCMAKE_PREFIX_PATH=${prefix}" -DCMAKE_BUILD_TYPE=Release "-DALLANINS_HEADER_ONLY=${HEADER_ONLY}"
        "-DCMAKE_CXX_FLAGS=${CONSUMER_CXX_FLAGS}")
else()
    run(${CMAKE_COMMAND} -S "${CONSUMER_DIR}" -B "${WORK_DIR}/build" -G "${GENERATOR}"
        "-DALLANINS_SOURCE_DIR=${ALLANINS_SOURCE_DIR}" -DCMAKE_BUILD_TYPE=Release
        "-DALLANINS_HEADER_ONLY=${HEADER_ONLY}")
endif()
if(EXPECT_LINK_ERROR)
    # the build must fail, and its message must name EXPECT_LINK_ERROR
    execute_process(COMMAND ${CMAKE_COMMAND} --build "${WORK_DIR}/build" RESULT_VARIABLE rc OUTPUT_VARIABLE out
                    ERROR_VARIABLE err)
    if(rc EQUAL 0)
        message(FATAL_ERROR "the build was expected to fail naming ${EXPECT_LINK_ERROR}, and it succeeded")
    endif()
    string(FIND "${out}${err}" "${EXPECT_LINK_ERROR}" at)
    if(at EQUAL -1)
        message(FATAL_ERROR "the build failed, but without naming ${EXPECT_LINK_ERROR}:\n${out}\n${err}")
    endif()
    message(STATUS "the build failed as expected, naming ${EXPECT_LINK_ERROR}")
    return()
endif()
run(${CMAKE_COMMAND} --build "${WORK_DIR}/build")
if(NOT EXECUTABLE)
    set(EXECUTABLE consumer)
endif()
run("${WORK_DIR}/build/${EXECUTABLE}")
