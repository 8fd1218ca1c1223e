// The error model's propagation for float, compiled once (see allanins/config.hpp): the article kernels and
// the generic covariance and envelope of every model (detail), and propagate() over them. The error
// model is split over four translation units (propagation and the rest, double and float) so that the
// heaviest ones build side by side on a small machine.
#include "allanins/error_model.hpp"

namespace allanins {
ALLANINS_DYNAMICS_INSTANCES(template, float)
namespace detail {
ALLANINS_PROPAGATION_INSTANCES(template, float)
ALLANINS_INCREMENTS_INSTANCES(template, float)
}  // namespace detail
ALLANINS_PROPAGATE_INSTANCES(template, float)
}  // namespace allanins
