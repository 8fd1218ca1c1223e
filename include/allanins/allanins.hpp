#pragma once
/// @file
/// @brief Umbrella header of the header-only core (Eigen only). The compiled spectral part has its own
/// header, allanins/spectral.hpp, and target, allanins::spectral.

#include "allanins/allan.hpp"
#include "allanins/confidence.hpp"
#include "allanins/error_dynamics.hpp"
#include "allanins/error_model.hpp"
#include "allanins/errors.hpp"
#include "allanins/navigation.hpp"
#include "allanins/noise_fit.hpp"
#include "allanins/noise_model.hpp"
#include "allanins/propagator.hpp"
#include "allanins/rk4.hpp"
#include "allanins/sensor_errors_from_fit.hpp"
#include "allanins/tau_grid.hpp"
#include "allanins/trajectory.hpp"
#include "allanins/units.hpp"
#include "allanins/version.hpp"
