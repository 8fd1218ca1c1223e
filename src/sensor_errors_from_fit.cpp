// The bridge from a noise fit to sensor errors, compiled once (see allanins/config.hpp).
#include "allanins/sensor_errors_from_fit.hpp"
#include "allanins/impl/sensor_errors_from_fit-inl.hpp"
