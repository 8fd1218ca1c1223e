#pragma once
// When the Allan sweeps and the noise identification use a second thread.

namespace allanins::detail {

/// Below this many element operations a statistic runs on one thread. Waking a second thread costs
/// little on an idle machine but up to a scheduler time slice (several ms) on a busy one, more than a
/// small job takes in all (2e7 operations: about 5 ms on one core); above it the threads pay off.
constexpr double kParallelWork = 2e7;

}  // namespace allanins::detail
