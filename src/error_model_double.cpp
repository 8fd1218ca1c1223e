// The error model's kernels and classes for double, compiled once (see allanins/config.hpp); double and
// float are separate translation units so that they build side by side.
#include "allanins/error_model.hpp"

namespace allanins {
namespace detail {
ALLANINS_PROPAGATION_INSTANCES(template, double)
}  // namespace detail
ALLANINS_PROPAGATE_INSTANCES(template, double)
ALLANINS_ERROR_BUDGET_INSTANCES(template, double)
ALLANINS_MONTE_CARLO_INSTANCES(template, double)
template struct SensorErrors<double>;
template SensorErrors<double> paper_sensor_errors<double>();
template class Trajectory<double>;
template class PaperTrajectory<double>;
template class LevelFlightTrajectory<double>;
template class CoordinatedTurnTrajectory<double>;
template class SampledTrajectory<double>;
template class NavigationTrajectory<double>;
template class ErrorPropagator<double>;
}  // namespace allanins
