// The noise-coefficient fit, compiled once (see allanins/config.hpp).
#include "allanins/noise_fit.hpp"
#include "allanins/impl/noise_fit-inl.hpp"
