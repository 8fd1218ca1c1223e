# Prove that a consumer can use allanins, from an install prefix and through add_subdirectory, in both
# forms: the compiled library (allanins::allanins) and the header-only one (consumer.header_only.*).
set(_work "${CMAKE_CURRENT_BINARY_DIR}/work")

# consumer_test(<name> <mode> <project dir> [<executable>])
function(consumer_test name mode dir)
    set(exe consumer)
    if(ARGC GREATER 3)
        set(exe ${ARGV3})
    endif()
    foreach(form IN ITEMS compiled header_only)
        if(form STREQUAL "compiled")
            set(test consumer.${name})
            set(ho OFF)
        else()
            set(test consumer.header_only.${name})
            set(ho ON)
        endif()
        add_test(NAME ${test}
            COMMAND ${CMAKE_COMMAND}
                -DMODE=${mode}
                -DHEADER_ONLY=${ho}
                -DALLANINS_BINARY_DIR=${PROJECT_BINARY_DIR}
                -DALLANINS_SOURCE_DIR=${PROJECT_SOURCE_DIR}
                -DCONSUMER_DIR=${dir}
                -DWORK_DIR=${_work}/${form}/${name}
                -DEXECUTABLE=${exe}
                -DGENERATOR=${CMAKE_GENERATOR}
                -P ${CMAKE_CURRENT_SOURCE_DIR}/run_consumer.cmake)
        # COST: ctest -j starts the slow builds first, beside the short unit tests, not after them
        set_tests_properties(${test} PROPERTIES TIMEOUT 600 COST 1000)
    endforeach()
endfunction()

consumer_test(find_package find_package ${CMAKE_CURRENT_SOURCE_DIR}/find_package)
consumer_test(add_subdirectory add_subdirectory ${CMAKE_CURRENT_SOURCE_DIR}/add_subdirectory)
# The C++ examples of examples/: the article's scenario and the step-wise propagator in a simulation
# loop, through the installed package.
consumer_test(example_paper_scenario find_package ${PROJECT_SOURCE_DIR}/examples/paper_scenario paper_scenario)
consumer_test(example_stepwise find_package ${PROJECT_SOURCE_DIR}/examples/stepwise stepwise)

# A program compiled with other vector flags than the compiled library (here AVX against the portable
# baseline) must fail to link, naming the Eigen alignment it expected (include/allanins/config.hpp),
# instead of running with mismatched matrix layouts.
if(NOT ALLANINS_NATIVE AND NOT ALLANINS_HEADER_ONLY AND CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    add_test(NAME consumer.abi_mismatch_is_a_link_error
        COMMAND ${CMAKE_COMMAND}
            -DMODE=find_package
            -DHEADER_ONLY=OFF
            -DCONSUMER_CXX_FLAGS=-mavx
            -DEXPECT_LINK_ERROR=allanins::abi::eigen_align_32_32
            -DALLANINS_BINARY_DIR=${PROJECT_BINARY_DIR}
            -DALLANINS_SOURCE_DIR=${PROJECT_SOURCE_DIR}
            -DCONSUMER_DIR=${CMAKE_CURRENT_SOURCE_DIR}/find_package
            -DWORK_DIR=${_work}/abi_mismatch
            -DGENERATOR=${CMAKE_GENERATOR}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/run_consumer.cmake)
    set_tests_properties(consumer.abi_mismatch_is_a_link_error PROPERTIES TIMEOUT 600)
endif()

if(TARGET allanins::spectral)
    # the compiled FFTW part (its own library whatever the core's form)
    add_test(NAME consumer.find_package_spectral
        COMMAND ${CMAKE_COMMAND}
            -DMODE=find_package
            -DHEADER_ONLY=OFF
            -DALLANINS_BINARY_DIR=${PROJECT_BINARY_DIR}
            -DALLANINS_SOURCE_DIR=${PROJECT_SOURCE_DIR}
            -DCONSUMER_DIR=${CMAKE_CURRENT_SOURCE_DIR}/spectral
            -DWORK_DIR=${_work}/spectral
            -DGENERATOR=${CMAKE_GENERATOR}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/run_consumer.cmake)
    set_tests_properties(consumer.find_package_spectral PROPERTIES TIMEOUT 600)
endif()
