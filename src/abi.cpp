// The symbol that records the Eigen alignment liballanins was compiled with (see allanins/config.hpp):
// a program compiled with other vector flags refers to another name and fails to link.
#include "allanins/config.hpp"

namespace allanins::abi {
extern const int ALLANINS_ABI_SYMBOL = EIGEN_MAX_ALIGN_BYTES;
}  // namespace allanins::abi
