#pragma once
// The definitions of sensor_errors_from_fit.hpp: included by that header in the header-only mode
// (ALLANINS_HEADER_ONLY), compiled once into liballanins otherwise (src/sensor_errors_from_fit.cpp).

#include "allanins/sensor_errors_from_fit.hpp"

namespace allanins {

ALLANINS_INLINE UnresolvedTerms parse_unresolved_terms(const std::string& name) {
    if (name == "bound") return UnresolvedTerms::bound;
    if (name == "zero") return UnresolvedTerms::zero;
    detail::throw_invalid("unresolved terms enter at their 'bound' or as 'zero', got '", name, "'");
}

ALLANINS_INLINE SensorErrors<double> sensor_errors_from_fit(const NoiseCoefficients& coeffs, const FitToSensorOptions& opt) {
    const Eigen::Index C = coeffs.value.rows();
    ALLANINS_CHECK(coeffs.value.cols() == kNoiseTerms, "sensor_errors_from_fit: the coefficients need ", kNoiseTerms,
                   " columns (Q, N, B, K, R), got ", coeffs.value.cols());
    ALLANINS_CHECK(coeffs.resolved.rows() == C && coeffs.resolved.cols() == kNoiseTerms,
                   "sensor_errors_from_fit: resolved is ", coeffs.resolved.rows(), " x ", coeffs.resolved.cols(),
                   ", the values ", C, " x ", coeffs.value.cols());
    ALLANINS_CHECK(opt.unresolved == UnresolvedTerms::bound || opt.unresolved == UnresolvedTerms::zero,
                   "sensor_errors_from_fit: unknown rule for unresolved terms ", static_cast<int>(opt.unresolved));
    static constexpr const char* axis_name[3] = {"x", "y", "z"};
    static constexpr const char* term_name[kNoiseTerms] = {"Q", "N", "B", "K", "R"};
    std::array<int, 6> all{opt.accel_channels[0], opt.accel_channels[1], opt.accel_channels[2],
                           opt.gyro_channels[0],  opt.gyro_channels[1],  opt.gyro_channels[2]};
    bool any = false;
    for (std::size_t i = 0; i < all.size(); ++i) {
        const int c = all[i];
        const char* sensor = i < 3 ? "accel" : "gyro";
        ALLANINS_CHECK(c >= -1 && c < C, "sensor_errors_from_fit: ", sensor, " ", axis_name[i % 3], " is channel ", c,
                       ", the fit has channels 0 .. ", C - 1, " (-1: no channel)");
        if (c < 0) continue;
        any = true;
        for (std::size_t k = 0; k < i; ++k)
            ALLANINS_CHECK(all[k] != c, "sensor_errors_from_fit: channel ", c, " is given to both ", k < 3 ? "accel" : "gyro",
                           " ", axis_name[k % 3], " and ", sensor, " ", axis_name[i % 3]);
    }
    ALLANINS_CHECK(any, "sensor_errors_from_fit: no sensor axis is mapped to a channel of the fit");

    SensorErrors<double> s;
    auto fill = [&](const std::array<int, 3>& channels, const char* sensor, SensorErrors<double>::Vector3& q,
                    SensorErrors<double>::Vector3& n, SensorErrors<double>::Vector3& b, SensorErrors<double>::Vector3& k) {
        SensorErrors<double>::Vector3* field[kNoiseTerms] = {&q, &n, &b, &k, nullptr};  // R: left out (file note)
        for (int axis = 0; axis < 3; ++axis) {
            const int c = channels[static_cast<std::size_t>(axis)];
            if (c < 0) continue;
            for (int j = 0; j < kNoiseTerms; ++j) {
                if (field[j] == nullptr) continue;
                const double v = coeffs.value(c, j);
                ALLANINS_CHECK(std::isfinite(v) && v >= 0.0, "sensor_errors_from_fit: ", sensor, " ", axis_name[axis],
                               " (channel ", c, ") term ", term_name[j], " must be finite and >= 0, got ", v);
                const bool keep = coeffs.resolved(c, j) || opt.unresolved == UnresolvedTerms::bound;
                (*field[j])(axis) = keep ? v : 0.0;
            }
        }
    };
    fill(opt.accel_channels, "accel", s.accel_quantization, s.accel_vrw, s.accel_bias_instability, s.accel_rrw);
    fill(opt.gyro_channels, "gyro", s.gyro_quantization, s.gyro_arw, s.gyro_bias_instability, s.gyro_rrw);
    s.validate();
    return s;
}

}  // namespace allanins
