// Noise identification, EDF and chi-squared intervals, compiled once (see allanins/config.hpp).
#include "allanins/confidence.hpp"
#include "allanins/impl/confidence-inl.hpp"

namespace allanins {
ALLANINS_FOR_EACH_DATA_TYPE(ALLANINS_CONFIDENCE_INSTANCE, template)
}  // namespace allanins
