#pragma once
/// @file
/// @brief Trajectories on the real Earth: the WGS-84 ellipsoid and normal gravity, and
/// NavigationTrajectory, a flight given as a flight log gives it (time, latitude, longitude, altitude,
/// NED velocity, roll / pitch / heading), with the specific force and body rates that an IMU on it
/// senses, from the navigation equations.
///
/// Design note.
/// - Frames. Navigation frame n: north, east, down (NED) at the vehicle. Body frame b: forward, right,
///   down (FRD). C_nb maps body to NED components; roll phi, pitch theta, heading psi compose as
///   C_nb = R_z(psi) R_y(theta) R_x(phi) (positive roll lowers the right wing, positive pitch raises the
///   nose, heading clockwise from north seen from above).
/// - The IMU's view (Titterton and Weston, Strapdown Inertial Navigation Technology, 2nd ed., ch. 3;
///   Groves, Principles of GNSS, Inertial, and Multisensor Integrated Navigation Systems, 2nd ed., 5.4):
///       f_b        = C_nb^T ( dv_n/dt + (2 w_ie + w_en) x v_n - g_n ),
///       w_ib_b     = w_nb_b + C_nb^T (w_ie + w_en),
///       w_ie       = W (cos L, 0, -sin L),
///       w_en       = (v_E / (R_E + h), -v_N / (R_N + h), -v_E tan L / (R_E + h)),
///       g_n        = (0, 0, gamma(L, h)),
///   with w_nb_b from the Euler-angle rates. Derivatives of the samples are taken by differentiating the
///   interpolating polynomial through the five nearest samples (4th order for smooth motion).
/// - Normal gravity: Somigliana's closed formula on WGS-84 with the second-order free-air correction
///   of NIMA TR8350.2 (3rd ed., 2000), eqs. 4-1 and 4-3.
/// - The article model can run on a NavigationTrajectory too (Trajectory::sample): its geographic frame
///   is x = north, y = up, z = east, and its body axes x forward, y up, z right.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <type_traits>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "allanins/config.hpp"
#include "allanins/errors.hpp"
#include "allanins/rk4.hpp"
#include "allanins/trajectory.hpp"
#include "allanins/units.hpp"

namespace allanins {

/// @brief The WGS-84 ellipsoid and its normal gravity (NIMA TR8350.2, 3rd ed., tables 3.1-3.4).
namespace wgs84 {
inline constexpr double a = 6378137.0;                  ///< semi-major axis, m
inline constexpr double f = 1.0 / 298.257223563;        ///< flattening
inline constexpr double e2 = f * (2.0 - f);             ///< first eccentricity squared
inline constexpr double b = a * (1.0 - f);              ///< semi-minor axis, m
inline constexpr double omega_ie = 7.292115e-5;         ///< Earth rotation rate, rad/s
inline constexpr double gm = 3.986004418e14;            ///< gravitational constant GM, m^3/s^2
inline constexpr double gamma_e = 9.7803253359;         ///< normal gravity at the equator, m/s^2
inline constexpr double gamma_p = 9.8321849378;         ///< normal gravity at the poles, m/s^2
inline constexpr double k_somigliana = (b * gamma_p) / (a * gamma_e) - 1.0;  ///< Somigliana's constant k
inline constexpr double m_ratio = omega_ie * omega_ie * a * a * b / gm;      ///< m = w^2 a^2 b / GM
}  // namespace wgs84

/// @brief Meridian radius of curvature R_N at latitude lat (rad), m.
template <typename Scalar>
Scalar meridian_radius(Scalar lat) {
    const double s = std::sin(double(lat));
    const double x = 1.0 - wgs84::e2 * s * s;
    return Scalar(wgs84::a * (1.0 - wgs84::e2) / (x * std::sqrt(x)));
}
/// @brief Transverse (prime vertical) radius of curvature R_E at latitude lat (rad), m.
template <typename Scalar>
Scalar transverse_radius(Scalar lat) {
    const double s = std::sin(double(lat));
    return Scalar(wgs84::a / std::sqrt(1.0 - wgs84::e2 * s * s));
}
/// @brief Normal gravity gamma(lat, h), m/s^2: Somigliana on the ellipsoid with the second-order
/// free-air term, gamma_0 (1 - 2/a (1 + f + m - 2 f sin^2 L) h + 3 h^2 / a^2) (TR8350.2 eq. 4-3).
template <typename Scalar>
Scalar normal_gravity(Scalar lat, Scalar h) {
    using namespace wgs84;
    const double s2 = std::pow(std::sin(double(lat)), 2), hh = double(h);
    const double g0 = gamma_e * (1.0 + k_somigliana * s2) / std::sqrt(1.0 - e2 * s2);
    return Scalar(g0 * (1.0 - 2.0 / a * (1.0 + f + m_ratio - 2.0 * f * s2) * hh + 3.0 * hh * hh / (a * a)));
}
/// @brief d gamma / d h, 1/s^2 (the free-air gradient of normal_gravity).
template <typename Scalar>
Scalar normal_gravity_dh(Scalar lat, Scalar h) {
    using namespace wgs84;
    const double s2 = std::pow(std::sin(double(lat)), 2), hh = double(h);
    const double g0 = gamma_e * (1.0 + k_somigliana * s2) / std::sqrt(1.0 - e2 * s2);
    return Scalar(g0 * (-2.0 / a * (1.0 + f + m_ratio - 2.0 * f * s2) + 6.0 * hh / (a * a)));
}
/// @brief d gamma / d lat, m/s^2/rad.
template <typename Scalar>
Scalar normal_gravity_dlat(Scalar lat, Scalar h) {
    const double d = 1e-6;
    return Scalar((double(normal_gravity(double(lat) + d, double(h))) - double(normal_gravity(double(lat) - d, double(h)))) /
                  (2 * d));
}
/// @brief The Schuler angular frequency sqrt(gamma / (R_N + h)) at (lat, h), rad/s.
template <typename Scalar>
Scalar schuler_frequency(Scalar lat, Scalar h) {
    return std::sqrt(normal_gravity(lat, h) / (meridian_radius(lat) + h));
}

/// @brief Rotation from body FRD to NED for roll, pitch, heading (rad): R_z(heading) R_y(pitch) R_x(roll).
template <typename Scalar>
Eigen::Matrix<Scalar, 3, 3> C_nb_from_rph(Scalar roll, Scalar pitch, Scalar heading) {
    // R_z, R_y, R_x here are the elementary rotations of trajectory.hpp (z about down in NED)
    return rotation_z(heading) * rotation_y(pitch) * rotation_x(roll);
}

/// @brief What the local-level error model samples at one instant (SI, angles in rad).
template <typename Scalar>
struct NavigationSample {
    using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
    Scalar lat = 0, lon = 0, alt = 0;  ///< geodetic latitude, longitude (rad), height above the ellipsoid (m)
    Vector3 v_n = Vector3::Zero();     ///< velocity, NED, m/s
    Eigen::Matrix<Scalar, 3, 3> C_nb = Eigen::Matrix<Scalar, 3, 3>::Identity();  ///< body FRD -> NED
    Vector3 f_b = Vector3::Zero();         ///< specific force, body FRD, m/s^2
    Vector3 omega_ib_b = Vector3::Zero();  ///< inertial body rate (what gyros sense), body FRD, rad/s
    Vector3 omega_nb_b = Vector3::Zero();  ///< body rate relative to NED, body FRD, rad/s
};

/// @brief A flight on the WGS-84 Earth, given by samples: time, latitude, longitude, altitude, NED
/// velocity, roll / pitch / heading; body axes forward-right-down. The specific force and the body
/// rates come from the navigation equations (file note). Between samples the position, velocity,
/// specific force and rates are linear and the attitude is slerped.
template <typename Scalar>
class NavigationTrajectory final : public Trajectory<Scalar> {
public:
    using typename Trajectory<Scalar>::Vector3;
    using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
    using RowMatrixX = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
    using Quaternion = Eigen::Quaternion<Scalar>;

    /// @param t            n >= 2 sample times, s, strictly increasing.
    /// @param lat_deg      n latitudes, deg, within (-89.9, 89.9).
    /// @param lon_deg      n longitudes, deg.
    /// @param alt_m        n heights above the ellipsoid, m.
    /// @param velocity_ned n x 3 velocities (north, east, down), m/s.
    /// @param rph_deg      n x 3 roll, pitch, heading, deg (pitch within (-89.9, 89.9)).
    /// @throws allanins::invalid_argument naming the argument for wrong sizes, non-finite values,
    /// non-increasing times or latitudes / pitch angles too close to +-90 deg.
    NavigationTrajectory(const Eigen::Ref<const Vector>& t, const Eigen::Ref<const Vector>& lat_deg,
                         const Eigen::Ref<const Vector>& lon_deg, const Eigen::Ref<const Vector>& alt_m,
                         const Eigen::Ref<const RowMatrixX>& velocity_ned, const Eigen::Ref<const RowMatrixX>& rph_deg);

    /// @brief A vehicle at rest at (lat, lon, alt), level, with the given heading; samples every dt_s.
    static NavigationTrajectory stationary(Scalar duration_s, Scalar lat_deg, Scalar lon_deg, Scalar alt_m,
                                           Scalar heading_deg = Scalar(0), Scalar dt_s = Scalar(1)) {
        return path(duration_s, lat_deg, lon_deg, alt_m, Scalar(0), heading_deg, Scalar(0), dt_s, path_kind::rhumb);
    }
    /// @brief Level flight at constant ground speed along a rhumb line (constant course).
    /// @param speed_m_s ground speed, m/s (>= 0); @param course_deg course clockwise from north, deg.
    static NavigationTrajectory rhumb_line(Scalar duration_s, Scalar lat_deg, Scalar lon_deg, Scalar alt_m,
                                           Scalar speed_m_s, Scalar course_deg, Scalar dt_s = Scalar(1)) {
        return path(duration_s, lat_deg, lon_deg, alt_m, speed_m_s, course_deg, Scalar(0), dt_s, path_kind::rhumb);
    }
    /// @brief Level flight at constant ground speed along a geodesic (great circle) of the ellipsoid at
    /// altitude: the course turns as d course / dt = v_E tan L / (R_E + h).
    static NavigationTrajectory great_circle(Scalar duration_s, Scalar lat_deg, Scalar lon_deg, Scalar alt_m,
                                             Scalar speed_m_s, Scalar initial_course_deg, Scalar dt_s = Scalar(1)) {
        return path(duration_s, lat_deg, lon_deg, alt_m, speed_m_s, initial_course_deg, Scalar(0), dt_s,
                    path_kind::great_circle);
    }
    /// @brief A level coordinated turn at constant ground speed: the course changes at turn_rate_deg_s
    /// (positive: to the right), roll = atan(V course' / g), no side force.
    static NavigationTrajectory coordinated_turn(Scalar duration_s, Scalar lat_deg, Scalar lon_deg, Scalar alt_m,
                                                 Scalar speed_m_s, Scalar turn_rate_deg_s, Scalar initial_course_deg = Scalar(0),
                                                 Scalar dt_s = Scalar(0.1)) {
        return path(duration_s, lat_deg, lon_deg, alt_m, speed_m_s, initial_course_deg, turn_rate_deg_s, dt_s,
                    path_kind::rhumb);
    }

    /// @brief The navigation sample at time t (s), interpolated.
    /// @throws allanins::invalid_argument for t outside [t_begin(), t_end()].
    NavigationSample<Scalar> nav_sample(Scalar t) const {
        std::size_t i0;
        const Scalar w = locate(t, i0);
        const NavigationSample<Scalar>& a = s_[i0];
        const NavigationSample<Scalar>& b = s_[i0 + 1];
        NavigationSample<Scalar> s;
        const Scalar u = Scalar(1) - w;
        s.lat = u * a.lat + w * b.lat;
        s.lon = u * a.lon + w * b.lon;
        s.alt = u * a.alt + w * b.alt;
        s.v_n = u * a.v_n + w * b.v_n;
        s.f_b = u * a.f_b + w * b.f_b;
        s.omega_ib_b = u * a.omega_ib_b + w * b.omega_ib_b;
        s.omega_nb_b = u * a.omega_nb_b + w * b.omega_nb_b;
        s.C_nb = q_[i0].slerp(w, q_[i0 + 1]).toRotationMatrix();
        return s;
    }

    /// @brief The article model's view (geographic x north, y up, z east; body x forward, y up, z right).
    TrajectorySample<Scalar> sample(Scalar t) const override {
        const NavigationSample<Scalar> n = nav_sample(t);
        const Eigen::Matrix<Scalar, 3, 3> P = ned_to_geographic();  // also FRD -> (forward, up, right)
        TrajectorySample<Scalar> s;
        s.C_gb = P * n.C_nb * P.transpose();
        s.f_b = P * n.f_b;
        s.omega_b = P * n.omega_nb_b;
        return s;
    }
    Scalar t_begin() const override { return t_.front(); }
    Scalar t_end() const override { return t_.back(); }
    /// @brief True when every sample is the same (a vehicle at rest).
    bool inputs_constant() const override { return constant_; }
    /// @brief Number of samples.
    std::size_t size() const { return t_.size(); }
    /// @brief The stored samples (with their specific force and rates).
    const std::vector<NavigationSample<Scalar>>& samples() const { return s_; }
    /// @brief The sample times, s.
    const std::vector<Scalar>& times() const { return t_; }

    /// @brief Earth rate in NED at latitude L (rad), rad/s.
    static Eigen::Vector3d earth_rate_n(double L) {
        return Eigen::Vector3d(wgs84::omega_ie * std::cos(L), 0.0, -wgs84::omega_ie * std::sin(L));
    }
    /// @brief Transport rate in NED at (L rad, h m) for the NED velocity v (m/s), rad/s.
    static Eigen::Vector3d transport_rate_n(double L, double h, const Eigen::Vector3d& v) {
        const double Rn = meridian_radius(L) + h, Re = transverse_radius(L) + h;
        return Eigen::Vector3d(v(1) / Re, -v(0) / Rn, -v(1) * std::tan(L) / Re);
    }
    /// @brief Maps NED components to the article's geographic (north, up, east) and FRD to (forward, up, right).
    static Eigen::Matrix<Scalar, 3, 3> ned_to_geographic() {
        Eigen::Matrix<Scalar, 3, 3> P;
        P << 1, 0, 0, 0, 0, -1, 0, 1, 0;
        return P;
    }

private:
    enum class path_kind { rhumb, great_circle };

    static Scalar checked_gravity(const Eigen::Ref<const Vector>& lat_deg, const Eigen::Ref<const Vector>& alt_m) {
        ALLANINS_CHECK(lat_deg.size() >= 1 && alt_m.size() >= 1, "NavigationTrajectory: need at least 2 samples");
        ALLANINS_CHECK(lat_deg.allFinite(), "NavigationTrajectory: lat_deg must be finite");
        ALLANINS_CHECK(alt_m.allFinite(), "NavigationTrajectory: alt_m must be finite");
        for (Eigen::Index i = 0; i < lat_deg.size(); ++i)
            ALLANINS_CHECK(std::abs(lat_deg(i)) < Scalar(89.9), "NavigationTrajectory: latitude must be within (-89.9, 89.9) deg, got ",
                           lat_deg(i), " at sample ", i);
        for (Eigen::Index i = 0; i < alt_m.size(); ++i)
            ALLANINS_CHECK(alt_m(i) > Scalar(-1e4) && alt_m(i) < Scalar(1e5), "NavigationTrajectory: altitude must be within (-10, 100) km, got ",
                           alt_m(i), " m at sample ", i);
        return Scalar(normal_gravity(double(lat_deg(0)) * units::deg, double(alt_m(0))));
    }

    /// Derivative at x[i] of the polynomial through the (up to) five samples nearest to i.
    static double poly_derivative(const std::vector<double>& x, const std::vector<double>& y, Eigen::Index i) {
        const Eigen::Index n = static_cast<Eigen::Index>(x.size());
        const Eigen::Index m = std::min<Eigen::Index>(5, n);
        const Eigen::Index j0 = std::min(std::max<Eigen::Index>(i - m / 2, 0), n - m);
        const double xi = x[i];
        bool flat = true;
        for (Eigen::Index k = j0; k < j0 + m; ++k) flat = flat && y[k] == y[j0];
        if (flat) return 0.0;  // exactly: a vehicle at rest has exactly constant inputs
        double d = 0;
        for (Eigen::Index k = j0; k < j0 + m; ++k) {
            // L_k'(xi) = sum_{l != k} 1/(x_k - x_l) prod_{r != k, l} (xi - x_r)/(x_k - x_r)
            double lk = 0;
            for (Eigen::Index l = j0; l < j0 + m; ++l) {
                if (l == k) continue;
                double p = 1.0 / (x[k] - x[l]);
                for (Eigen::Index r = j0; r < j0 + m; ++r)
                    if (r != k && r != l) p *= (xi - x[r]) / (x[k] - x[r]);
                lk += p;
            }
            d += lk * y[k];
        }
        return d;
    }

    /// Samples a level path at constant speed: latitude, longitude and course integrated by RK4 with
    /// L' = V cos c / (R_N + h), lon' = V sin c / ((R_E + h) cos L), c' = turn rate (+ V sin c tan L /
    /// (R_E + h) on a great circle).
    static NavigationTrajectory path(Scalar duration, Scalar lat_deg, Scalar lon_deg, Scalar alt, Scalar speed,
                                     Scalar course_deg, Scalar turn_deg_s, Scalar dt, path_kind kind);

    Scalar locate(Scalar t, std::size_t& i0) const {
        const Scalar slack = Scalar(64) * std::numeric_limits<Scalar>::epsilon() *
                             std::max({Scalar(1), std::abs(t_.front()), std::abs(t_.back())});
        ALLANINS_CHECK(t >= t_.front() - slack && t <= t_.back() + slack, "NavigationTrajectory: time ", t,
                       " s is outside the samples' range [", t_.front(), ", ", t_.back(), "] s");
        t = std::min(std::max(t, t_.front()), t_.back());
        auto it = std::upper_bound(t_.begin(), t_.end(), t);
        std::size_t i1 = static_cast<std::size_t>(it - t_.begin());
        if (i1 >= t_.size()) i1 = t_.size() - 1;
        i0 = i1 - 1;
        return (t - t_[i0]) / (t_[i1] - t_[i0]);
    }

    std::vector<Scalar> t_;
    std::vector<NavigationSample<Scalar>> s_;
    std::vector<Quaternion> q_;
    bool constant_ = false;
};

// The constructor and the path sampler, defined out of the class so that `extern template class` below
// keeps every translation unit but the library from compiling them again (a member defined in the class
// is inline, and the compilers instantiate inline members for inlining).
template <typename Scalar>
NavigationTrajectory<Scalar>::NavigationTrajectory(const Eigen::Ref<const Vector>& t, const Eigen::Ref<const Vector>& lat_deg,
    const Eigen::Ref<const Vector>& lon_deg, const Eigen::Ref<const Vector>& alt_m,
    const Eigen::Ref<const RowMatrixX>& velocity_ned, const Eigen::Ref<const RowMatrixX>& rph_deg)
    : Trajectory<Scalar>(checked_gravity(lat_deg, alt_m)) {
    const Eigen::Index n = t.size();
    ALLANINS_CHECK(n >= 2, "NavigationTrajectory: need at least 2 samples, got ", n);
    auto same = [&](Eigen::Index m, const char* name) {
        ALLANINS_CHECK(m == n, "NavigationTrajectory: ", name, " must have n = ", n, " rows, got ", m);
    };
    same(lat_deg.size(), "lat_deg");
    same(lon_deg.size(), "lon_deg");
    same(alt_m.size(), "alt_m");
    same(velocity_ned.rows(), "velocity_ned");
    same(rph_deg.rows(), "rph_deg");
    ALLANINS_CHECK(velocity_ned.cols() == 3, "NavigationTrajectory: velocity_ned must be n x 3, got ", velocity_ned.cols(), " columns");
    ALLANINS_CHECK(rph_deg.cols() == 3, "NavigationTrajectory: rph_deg must be n x 3, got ", rph_deg.cols(), " columns");
    ALLANINS_CHECK(t.allFinite(), "NavigationTrajectory: t must be finite");
    for (Eigen::Index i = 1; i < n; ++i)
        ALLANINS_CHECK(t(i) > t(i - 1), "NavigationTrajectory: t must be strictly increasing, t[", i, "] = ", t(i),
                       " after t[", i - 1, "] = ", t(i - 1));
    ALLANINS_CHECK(lon_deg.allFinite(), "NavigationTrajectory: lon_deg must be finite");
    ALLANINS_CHECK(velocity_ned.allFinite(), "NavigationTrajectory: velocity_ned must be finite");
    ALLANINS_CHECK(rph_deg.allFinite(), "NavigationTrajectory: rph_deg must be finite");
    for (Eigen::Index i = 0; i < n; ++i)
        ALLANINS_CHECK(std::abs(rph_deg(i, 1)) < Scalar(89.9), "NavigationTrajectory: pitch must be within (-89.9, 89.9) deg, got ",
                       rph_deg(i, 1), " at sample ", i);
    const double d2r = units::deg;
    t_.assign(t.data(), t.data() + n);
    s_.resize(static_cast<std::size_t>(n));
    q_.resize(static_cast<std::size_t>(n));
    // angles in rad, unwrapped so that differences are continuous
    std::vector<double> roll(n), pitch(n), head(n);
    for (Eigen::Index i = 0; i < n; ++i) {
        roll[i] = rph_deg(i, 0) * d2r;
        pitch[i] = rph_deg(i, 1) * d2r;
        head[i] = rph_deg(i, 2) * d2r;
        if (i > 0) {
            roll[i] = roll[i - 1] + std::remainder(roll[i] - roll[i - 1], 2 * units::pi);
            head[i] = head[i - 1] + std::remainder(head[i] - head[i - 1], 2 * units::pi);
        }
    }
    std::vector<double> tt(t.data(), t.data() + n);
    auto deriv = [&](const std::vector<double>& y, Eigen::Index i) { return poly_derivative(tt, y, i); };
    std::vector<double> vn(n), ve(n), vd(n);
    for (Eigen::Index i = 0; i < n; ++i) {
        vn[i] = velocity_ned(i, 0);
        ve[i] = velocity_ned(i, 1);
        vd[i] = velocity_ned(i, 2);
    }
    for (Eigen::Index i = 0; i < n; ++i) {
        NavigationSample<Scalar>& s = s_[static_cast<std::size_t>(i)];
        s.lat = Scalar(lat_deg(i) * d2r);
        s.lon = Scalar(lon_deg(i) * d2r);
        s.alt = alt_m(i);
        s.v_n = velocity_ned.row(i).transpose();
        const Eigen::Matrix3d C = C_nb_from_rph(roll[i], pitch[i], head[i]);
        s.C_nb = C.cast<Scalar>();
        const double L = double(lat_deg(i)) * d2r, h = double(alt_m(i));
        const Eigen::Vector3d v(vn[i], ve[i], vd[i]);
        const Eigen::Vector3d w_ie = earth_rate_n(L), w_en = transport_rate_n(L, h, v);
        const Eigen::Vector3d dv(deriv(vn, i), deriv(ve, i), deriv(vd, i));
        const Eigen::Vector3d g_n(0, 0, normal_gravity(L, h));
        const Eigen::Vector3d f_n = dv + (2 * w_ie + w_en).cross(v) - g_n;
        const double dr = deriv(roll, i), dp = deriv(pitch, i), dh = deriv(head, i);
        const double sr = std::sin(roll[i]), cr = std::cos(roll[i]), sp = std::sin(pitch[i]), cp = std::cos(pitch[i]);
        const Eigen::Vector3d w_nb(dr - dh * sp, dp * cr + dh * sr * cp, -dp * sr + dh * cr * cp);
        s.f_b = (C.transpose() * f_n).cast<Scalar>();
        s.omega_nb_b = w_nb.cast<Scalar>();
        s.omega_ib_b = (w_nb + C.transpose() * (w_ie + w_en)).cast<Scalar>();
        q_[static_cast<std::size_t>(i)] = Quaternion(s.C_nb).normalized();
    }
    constant_ = true;
    for (const auto& s : s_) {
        const auto& a = s_.front();
        constant_ = constant_ && s.lat == a.lat && s.lon == a.lon && s.alt == a.alt && s.v_n == a.v_n &&
                    s.C_nb == a.C_nb && s.f_b == a.f_b && s.omega_ib_b == a.omega_ib_b && s.omega_nb_b == a.omega_nb_b;
    }
}

template <typename Scalar>
NavigationTrajectory<Scalar> NavigationTrajectory<Scalar>::path(Scalar duration, Scalar lat_deg, Scalar lon_deg,
    Scalar alt, Scalar speed, Scalar course_deg, Scalar turn_deg_s, Scalar dt, path_kind kind) {
    ALLANINS_CHECK(std::isfinite(duration) && duration > Scalar(0), "NavigationTrajectory: duration must be finite and > 0 s, got ", duration);
    ALLANINS_CHECK(std::isfinite(dt) && dt > Scalar(0) && dt <= duration, "NavigationTrajectory: dt must be in (0, duration], got ", dt, " s");
    ALLANINS_CHECK(std::isfinite(speed) && speed >= Scalar(0), "NavigationTrajectory: speed must be finite and >= 0 m/s, got ", speed);
    ALLANINS_CHECK(std::isfinite(course_deg) && std::isfinite(turn_deg_s), "NavigationTrajectory: course and turn rate must be finite");
    ALLANINS_CHECK(std::isfinite(lat_deg) && std::abs(lat_deg) < Scalar(89.9), "NavigationTrajectory: latitude must be within (-89.9, 89.9) deg, got ", lat_deg);
    const double d2r = units::deg;
    const double n_d = std::ceil(double(duration) / double(dt) - 1e-9);
    const Eigen::Index n = static_cast<Eigen::Index>(n_d) + 1;
    ALLANINS_CHECK(n <= 100000000, "NavigationTrajectory: too many samples (", n, "); use a larger dt");
    const double V = speed, h = alt, w = turn_deg_s * d2r;
    const bool gc = kind == path_kind::great_circle;
    auto rhs = [&](double, const Eigen::Vector3d& y) {  // y = (L, lon, course)
        const double Rn = meridian_radius(y(0)) + h, Re = transverse_radius(y(0)) + h;
        const double ve = V * std::sin(y(2));
        return Eigen::Vector3d(V * std::cos(y(2)) / Rn, ve / (Re * std::cos(y(0))),
                               w + (gc ? ve * std::tan(y(0)) / Re : 0.0));
    };
    Vector t(n), lat(n), lon(n), altv(n);
    RowMatrixX vel(n, 3), rph(n, 3);
    Eigen::Vector3d y(lat_deg * d2r, lon_deg * d2r, course_deg * d2r);
    const double g = normal_gravity(double(lat_deg) * d2r, h);
    const double roll = std::atan2(V * w, g);
    for (Eigen::Index i = 0; i < n; ++i) {
        const double ti = std::min(double(i) * double(dt), double(duration));
        if (i > 0) {
            const double prev = std::min(double(i - 1) * double(dt), double(duration));
            y = rk4_step(rhs, prev, y, ti - prev);
        }
        t(i) = Scalar(ti);
        lat(i) = Scalar(y(0) / d2r);
        lon(i) = Scalar(y(1) / d2r);
        altv(i) = Scalar(h);
        vel.row(i) << Scalar(V * std::cos(y(2))), Scalar(V * std::sin(y(2))), Scalar(0);
        rph.row(i) << Scalar(roll / d2r), Scalar(0), Scalar(std::remainder(y(2), 2 * units::pi) / d2r);
    }
    return NavigationTrajectory(t, lat, lon, altv, vel, rph);
}

using NavigationTrajectoryd = NavigationTrajectory<double>;
using NavigationTrajectoryf = NavigationTrajectory<float>;

#if !defined(ALLANINS_HEADER_ONLY)
// compiled once, in liballanins (src/error_model_double.cpp, src/error_model_float.cpp)
extern template class NavigationTrajectory<double>;
extern template class NavigationTrajectory<float>;
#endif

}  // namespace allanins
