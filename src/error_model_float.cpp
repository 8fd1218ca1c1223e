// The error model's kernels and classes for float, compiled once (see allanins/config.hpp); double and
// float are separate translation units so that they build side by side.
#include "allanins/error_model.hpp"

namespace allanins {
namespace detail {
ALLANINS_PROPAGATION_INSTANCES(template, float)
}  // namespace detail
ALLANINS_PROPAGATE_INSTANCES(template, float)
ALLANINS_ERROR_BUDGET_INSTANCES(template, float)
ALLANINS_MONTE_CARLO_INSTANCES(template, float)
template struct SensorErrors<float>;
template SensorErrors<float> paper_sensor_errors<float>();
template class Trajectory<float>;
template class PaperTrajectory<float>;
template class LevelFlightTrajectory<float>;
template class CoordinatedTurnTrajectory<float>;
template class SampledTrajectory<float>;
template class NavigationTrajectory<float>;
template class ErrorPropagator<float>;
}  // namespace allanins
