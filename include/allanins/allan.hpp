#pragma once
/// @file
/// @brief The Allan family of deviations (NIST SP 1065, section 5.2): overlapping and non-overlapping
/// Allan, modified Allan, time deviation, overlapping and non-overlapping Hadamard.
///
/// Design note.
/// - Every input is first turned into one normalised phase record per channel, u[k] (k = 0..Nx-1), in
///   units of rate * tau0, so that a difference u[i+m] - u[i] divided by m is the average rate over m
///   samples. Rate samples y (N of them) give Nx = N + 1 points, u[0] = 0, u[k+1] = u[k] + y[k];
///   increments per tick d give u[k+1] = u[k] + d[k] / tau0; phase (integrated) samples x give
///   Nx = N points, u[k] = x[k] / tau0.
/// - Before integrating, the mean rate is removed (for phase input, the straight line through the end
///   points). Every statistic here is a second or third difference of phase, blind to a constant rate,
///   so the result is unchanged in exact arithmetic; numerically it keeps a channel that carries a
///   large constant (gravity on an accelerometer, Earth rate on a gyro) from burying the noise under the
///   rounding error of a steep ramp. The running sum is Kahan-compensated.
/// - Definitions (tau = m tau0; sums over the n terms, deviations in the units of the rate input):
///     oadev^2 = sum (u[i+2m] - 2u[i+m] + u[i])^2 / (2 m^2 n),          n = Nx - 2m     (SP 1065 eq. 11)
///     adev^2  = the same with i = 0, m, 2m, ...,                    n = floor((Nx-1)/m) - 1 (eq. 7)
///     mdev^2  = sum_j (sum_{i=j}^{j+m-1} (u[i+2m] - 2u[i+m] + u[i]))^2 / (2 m^4 n),
///                                                                  n = Nx - 3m + 1 (eq. 14)
///     tdev    = tau / sqrt(3) * mdev (in the units of the integrated input)         (eq. 15)
///     ohdev^2 = sum (u[i+3m] - 3u[i+2m] + 3u[i+m] - u[i])^2 / (6 m^2 n), n = Nx - 3m (eq. 18)
///     hdev^2  = the same with i = 0, m, 2m, ...,                     n = floor((Nx-1)/m) - 2 (eq. 17)
///   n is what Stable32 prints in its `#` column and allantools returns as `n`.
/// - Cost: O(Nx) per averaging factor, so O(N log N) on the octave grid. Averaging factors run in
///   parallel when the program is compiled with OpenMP.

#include <Eigen/Core>

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <type_traits>
#include <vector>

#include "allanins/detail/allan_kernels.hpp"
#include "allanins/errors.hpp"
#include "allanins/tau_grid.hpp"

namespace allanins {

/// How samples relate to the rate: rate (e.g. deg/s, m/s^2, fractional frequency), increment per tick
/// (angle or velocity increment, rate * tau0), or phase (integrated value: angle, velocity, time error).
enum class DataType { rate, increment, phase };

/// The statistics of this header.
enum class Statistic { adev, oadev, mdev, tdev, hdev, ohdev };

/// Short name of a statistic ("oadev", ...), as allantools and Stable32 call them.
inline const char* name(Statistic s) {
    switch (s) {
        case Statistic::adev: return "adev";
        case Statistic::oadev: return "oadev";
        case Statistic::mdev: return "mdev";
        case Statistic::tdev: return "tdev";
        case Statistic::hdev: return "hdev";
        case Statistic::ohdev: return "ohdev";
    }
    return "?";
}

/// @brief One statistic evaluated over a tau grid, for one or many channels.
struct AllanResult {
    Statistic statistic = Statistic::oadev;
    double tau0 = 1.0;                 ///< sample period, s
    Eigen::Index n_phase = 0;          ///< phase points per channel (N + 1 for rate or increment input)
    std::vector<std::int64_t> m;       ///< averaging factors, tau = m tau0
    Eigen::VectorXd taus;              ///< averaging times, s (M)
    Eigen::MatrixXd dev;               ///< deviation, M x C, in the units of the rate input (tdev: of its integral)
    Eigen::Matrix<std::int64_t, Eigen::Dynamic, Eigen::Dynamic> n;  ///< number of terms, M x C
};

/// @brief The largest averaging factor for which @p s has at least one term, given @p n_phase points.
inline std::int64_t max_averaging_factor(Statistic s, std::int64_t n_phase) {
    switch (s) {
        case Statistic::adev:
        case Statistic::oadev: return (n_phase - 1) / 2;
        case Statistic::mdev:
        case Statistic::tdev: return n_phase / 3;
        case Statistic::hdev:
        case Statistic::ohdev: return (n_phase - 1) / 3;
    }
    return 0;
}

/// @brief Number of terms of @p s at averaging factor @p m for @p n_phase phase points.
inline std::int64_t number_of_terms(Statistic s, std::int64_t n_phase, std::int64_t m) {
    switch (s) {
        case Statistic::oadev: return n_phase - 2 * m;
        case Statistic::adev: return (n_phase - 1) / m - 1;
        case Statistic::mdev:
        case Statistic::tdev: return n_phase - 3 * m + 1;
        case Statistic::ohdev: return n_phase - 3 * m;
        case Statistic::hdev: return (n_phase - 1) / m - 2;
    }
    return 0;
}

namespace detail {

inline const char* data_type_name(DataType t) {
    switch (t) {
        case DataType::rate: return "rate";
        case DataType::increment: return "increment";
        case DataType::phase: return "phase";
    }
    return "?";
}

inline std::int64_t min_samples(Statistic s, DataType t) {
    // phase points needed for m = 1: 3 for the Allan family, 4 for the Hadamard family
    const std::int64_t nx = (s == Statistic::hdev || s == Statistic::ohdev) ? 4 : 3;
    return t == DataType::phase ? nx : nx - 1;
}

/// Checks the samples of every channel; throws naming the first non-finite one.
template <typename Derived>
void check_finite(const Eigen::MatrixBase<Derived>& data) {
    for (Eigen::Index c = 0; c < data.cols(); ++c)
        for (Eigen::Index i = 0; i < data.rows(); ++i)
            if (!std::isfinite(static_cast<double>(data(i, c))))
                throw_invalid("sample ", i, " of channel ", c, " is not finite (", static_cast<double>(data(i, c)),
                              ")");
}

/// Writes the normalised phase record of channel @p c into @p u (see the file's design note).
template <typename Derived>
void to_phase(const Eigen::MatrixBase<Derived>& data, Eigen::Index c, DataType type, double rate,
              std::vector<double>& u) {
    const Eigen::Index N = data.rows();
    auto at = [&](Eigen::Index i) { return static_cast<double>(data(i, c)); };
    if (type == DataType::phase) {
        u.resize(static_cast<std::size_t>(N));
        const double x0 = at(0);
        const double slope = (at(N - 1) - x0) / static_cast<double>(N - 1);
        for (Eigen::Index k = 0; k < N; ++k)
            u[static_cast<std::size_t>(k)] = ((at(k) - x0) - slope * static_cast<double>(k)) * rate;
        return;
    }
    const double scale = type == DataType::increment ? rate : 1.0;
    // mean rate, pairwise-accurate enough via Kahan summation
    double s = 0.0, comp = 0.0;
    for (Eigen::Index i = 0; i < N; ++i) {
        const double y = at(i) - comp;
        const double t = s + y;
        comp = (t - s) - y;
        s = t;
    }
    const double mean = s / static_cast<double>(N);
    u.resize(static_cast<std::size_t>(N + 1));
    u[0] = 0.0;
    s = 0.0;
    comp = 0.0;
    for (Eigen::Index i = 0; i < N; ++i) {
        const double y = (at(i) - mean) * scale - comp;
        const double t = s + y;
        comp = (t - s) - y;
        s = t;
        u[static_cast<std::size_t>(i + 1)] = s;
    }
}

inline double statistic_value(Statistic st, const std::vector<double>& u, std::int64_t m, std::int64_t n,
                              double tau0) {
    const double* p = u.data();
    const auto nx = static_cast<Eigen::Index>(u.size());
    const double md = static_cast<double>(m), nd = static_cast<double>(n);
    switch (st) {
        case Statistic::oadev: return std::sqrt(sum_sq_diff2(p, n, m, 1) / (2.0 * md * md * nd));
        case Statistic::adev: return std::sqrt(sum_sq_diff2(p, n, m, m) / (2.0 * md * md * nd));
        case Statistic::ohdev: return std::sqrt(sum_sq_diff3(p, n, m, 1) / (6.0 * md * md * nd));
        case Statistic::hdev: return std::sqrt(sum_sq_diff3(p, n, m, m) / (6.0 * md * md * nd));
        case Statistic::mdev:
        case Statistic::tdev: {
            const double mod = std::sqrt(sum_sq_mod(p, nx, m) / (2.0 * md * md * md * md * nd));
            return st == Statistic::mdev ? mod : md * tau0 / std::sqrt(3.0) * mod;
        }
    }
    return std::numeric_limits<double>::quiet_NaN();
}

}  // namespace detail

/// @brief Evaluates statistic @p s of every column of @p data over the grid @p taus.
/// @param data   N x C samples (one column per channel; a vector is one channel), float or double.
/// @param rate   sample rate, Hz (tau0 = 1 / rate s); > 0 and finite.
/// @param type   what the samples are (rate, increment per tick, or phase).
/// @param taus   the tau grid (default: octave).
/// @return taus in s, deviations M x C in the units of the rate input (tdev: of the integrated input),
///         and the number of terms of each point.
/// @throws invalid_argument for a rate that is not positive and finite, too few samples for the
///         statistic, a non-finite sample (named by index and channel), an empty or out-of-range tau list,
///         or a grid so large that it would run for tens of minutes.
template <typename Derived>
AllanResult deviation(Statistic s, const Eigen::MatrixBase<Derived>& data, double rate,
                      DataType type = DataType::rate, const TauSpec& taus = TauSpec::octave()) {
    using Scalar = typename Derived::Scalar;
    static_assert(std::is_floating_point<Scalar>::value, "allanins: data must be float or double");
    ALLANINS_CHECK(std::isfinite(rate) && rate > 0.0, "the sample rate must be positive and finite, got ", rate,
                   " Hz");
    ALLANINS_CHECK(data.cols() >= 1, "the data have no channel (0 columns)");
    const std::int64_t N = data.rows();
    const std::int64_t need = detail::min_samples(s, type);
    ALLANINS_CHECK(N >= need, name(s), " needs at least ", need, " ", detail::data_type_name(type),
                   " samples, got ", N);
    detail::check_finite(data);

    const double tau0 = 1.0 / rate;
    const std::int64_t nx = type == DataType::phase ? N : N + 1;
    AllanResult r;
    r.statistic = s;
    r.tau0 = tau0;
    r.n_phase = nx;
    r.m = make_grid(taus, tau0, max_averaging_factor(s, nx));
    const auto M = static_cast<Eigen::Index>(r.m.size());

    double work = 0.0;
    for (std::int64_t m : r.m) work += static_cast<double>(s == Statistic::adev || s == Statistic::hdev ? nx / m : nx);
    ALLANINS_CHECK(work * static_cast<double>(data.cols()) <= 2e12, "the tau grid asks for ", M,
                   " averaging times over ", nx, " points: about ", work * static_cast<double>(data.cols()),
                   " operations; use a log-spaced grid (per_decade) instead");

    r.taus.resize(M);
    r.n.resize(M, data.cols());
    r.dev.resize(M, data.cols());
    for (Eigen::Index k = 0; k < M; ++k) {
        r.taus[k] = static_cast<double>(r.m[static_cast<std::size_t>(k)]) * tau0;
        r.n.row(k).setConstant(number_of_terms(s, nx, r.m[static_cast<std::size_t>(k)]));
    }

    std::vector<double> u;
    for (Eigen::Index c = 0; c < data.cols(); ++c) {
        detail::to_phase(data, c, type, rate, u);
#if defined(_OPENMP)
#pragma omp parallel for schedule(dynamic, 1)
#endif
        for (Eigen::Index k = 0; k < M; ++k) {
            const std::int64_t m = r.m[static_cast<std::size_t>(k)];
            r.dev(k, c) = detail::statistic_value(s, u, m, r.n(k, c), tau0);
        }
    }
    return r;
}

/// Overlapping Allan deviation (NIST SP 1065 eq. 11). See deviation().
template <typename Derived>
AllanResult oadev(const Eigen::MatrixBase<Derived>& data, double rate, DataType type = DataType::rate,
                  const TauSpec& taus = TauSpec::octave()) {
    return deviation(Statistic::oadev, data, rate, type, taus);
}
/// Non-overlapping Allan deviation (NIST SP 1065 eq. 7). See deviation().
template <typename Derived>
AllanResult adev(const Eigen::MatrixBase<Derived>& data, double rate, DataType type = DataType::rate,
                 const TauSpec& taus = TauSpec::octave()) {
    return deviation(Statistic::adev, data, rate, type, taus);
}
/// Modified Allan deviation (NIST SP 1065 eq. 14). See deviation().
template <typename Derived>
AllanResult mdev(const Eigen::MatrixBase<Derived>& data, double rate, DataType type = DataType::rate,
                 const TauSpec& taus = TauSpec::octave()) {
    return deviation(Statistic::mdev, data, rate, type, taus);
}
/// Time deviation, tau / sqrt(3) * mdev, in the units of the integrated input (NIST SP 1065 eq. 15).
template <typename Derived>
AllanResult tdev(const Eigen::MatrixBase<Derived>& data, double rate, DataType type = DataType::rate,
                 const TauSpec& taus = TauSpec::octave()) {
    return deviation(Statistic::tdev, data, rate, type, taus);
}
/// Non-overlapping Hadamard deviation (NIST SP 1065 eq. 17). See deviation().
template <typename Derived>
AllanResult hdev(const Eigen::MatrixBase<Derived>& data, double rate, DataType type = DataType::rate,
                 const TauSpec& taus = TauSpec::octave()) {
    return deviation(Statistic::hdev, data, rate, type, taus);
}
/// Overlapping Hadamard deviation (NIST SP 1065 eq. 18). See deviation().
template <typename Derived>
AllanResult ohdev(const Eigen::MatrixBase<Derived>& data, double rate, DataType type = DataType::rate,
                  const TauSpec& taus = TauSpec::octave()) {
    return deviation(Statistic::ohdev, data, rate, type, taus);
}

}  // namespace allanins
