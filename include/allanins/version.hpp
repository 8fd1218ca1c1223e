#pragma once
/// @file
/// @brief The library version: the one place it is written (CMake and the Python build read it here).

#define ALLANINS_VERSION_MAJOR 0
#define ALLANINS_VERSION_MINOR 1
#define ALLANINS_VERSION_PATCH 0
#define ALLANINS_VERSION_STRING "0.1.0"
