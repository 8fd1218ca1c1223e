find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
if(NOT pybind11_DIR AND NOT SKBUILD)
    # pybind11 installed from PyPI tells where its CMake package is.
    execute_process(COMMAND "${Python_EXECUTABLE}" -m pybind11 --cmakedir
                    OUTPUT_VARIABLE _pybind11_dir OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE _rc)
    if(_rc EQUAL 0)
        set(pybind11_DIR "${_pybind11_dir}")
    endif()
endif()
find_package(pybind11 CONFIG REQUIRED)

# No link-time optimization for the module (pybind11 adds -flto=auto -fno-fat-lto-objects in Release unless
# CMAKE_INTERPROCEDURAL_OPTIMIZATION is defined): with it every object holds only GCC's intermediate code
# and the link compiles all the bindings again, in every build, where ccache cannot serve it (most of a
# warm wheel build). The computing code is in liballanins, which never had LTO; the glue loses nothing.
set(CMAKE_INTERPROCEDURAL_OPTIMIZATION OFF)

# One bind_<concept>.cpp per concept, all called from module.cpp.
file(GLOB _allanins_bind_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp")
pybind11_add_module(_core ${_allanins_bind_sources})
target_link_libraries(_core PRIVATE allanins::allanins allanins_build_flags)
# Compiled as two unity units (CMake's UNITY_BUILD, the groups balanced by their compile times), not
# nine: every unit pays about 6 CPU s for pybind11's headers alone (its 3.x headers emit code in each)
# and instantiates the same casters again; two cost 83 CPU s against 148 for the nine. The files stay
# one per concept; names in their anonymous namespaces must not clash within a group (bind_allan and
# bind_total each have a run(), hence different groups).
set_target_properties(_core PROPERTIES UNITY_BUILD ON UNITY_BUILD_MODE GROUP)
set_source_files_properties(src/bind_enums.cpp src/bind_noise.cpp src/bind_results.cpp src/bind_total.cpp src/module.cpp
                            PROPERTIES UNITY_GROUP a)
set_source_files_properties(src/bind_error_model.cpp src/bind_allan.cpp src/bind_aided.cpp src/bind_spectral.cpp
                            PROPERTIES UNITY_GROUP b)
if(TARGET allanins::spectral)
    target_link_libraries(_core PRIVATE allanins::spectral)
    target_compile_definitions(_core PRIVATE ALLANINS_HAVE_SPECTRAL=1)
endif()
target_compile_definitions(_core PRIVATE ALLANINS_VERSION_INFO=${PROJECT_VERSION})
install(TARGETS _core LIBRARY DESTINATION allanins)

# Outside a wheel build, lay out an importable package in the build tree for development:
#   PYTHONPATH=<build>/pypkg python -m pytest tests/python
if(NOT SKBUILD)
    add_custom_command(TARGET _core POST_BUILD
        COMMAND ${CMAKE_COMMAND} -E copy_directory ${CMAKE_CURRENT_SOURCE_DIR}/allanins
                ${CMAKE_BINARY_DIR}/pypkg/allanins
        COMMAND ${CMAKE_COMMAND} -E copy $<TARGET_FILE:_core> ${CMAKE_BINARY_DIR}/pypkg/allanins/
        VERBATIM)
endif()
