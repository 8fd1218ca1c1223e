// Records with gaps (segments.hpp), compiled once (see allanins/config.hpp).
#include "allanins/segments.hpp"
#include "allanins/impl/segments-inl.hpp"
