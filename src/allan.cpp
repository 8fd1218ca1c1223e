// The Allan sweeps, compiled once (see allanins/config.hpp).
#include "allanins/allan.hpp"
#include "allanins/impl/allan-inl.hpp"

namespace allanins::detail {
template void integrate<double>(const double*, Eigen::Index, Eigen::Index, double, double*);
template void integrate<float>(const float*, Eigen::Index, Eigen::Index, double, double*);
}  // namespace allanins::detail

namespace allanins {
ALLANINS_FOR_EACH_DATA_TYPE(ALLANINS_ALLAN_INSTANCE, template)
}  // namespace allanins
