#pragma once
/// @file
/// @brief Averaging-time grids: which tau = m * tau0 a statistic is evaluated at.
///
/// Design note. Every statistic is evaluated at whole averaging factors m >= 1 (tau = m tau0).
/// A grid is described by a TauSpec and turned into a sorted list of unique m by make_grid(), given
/// the largest m the statistic allows for the record (see allan.hpp, max_averaging_factor()).
///   - octave:        m = 1, 2, 4, 8, ...      (allantools' and MATLAB allanvar's octave grid)
///   - decade:        m = 1, 2, 4, 10, 20, 40, 100, ...   (Stable32's decade grid)
///   - per_decade(P): m = round(10^(k/P)), k = 0, 1, ..., duplicates removed
///   - all:           m = 1, 2, 3, ..., max
///   - list(taus):    m = round(tau / tau0) for each tau given in seconds; sorted, duplicates removed.
/// Generated grids stop at the statistic's largest m. An explicit list is never trimmed silently:
/// a tau that rounds to m < 1 or beyond the largest m is an error.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

#include "allanins/errors.hpp"

namespace allanins {

/// @brief Description of a tau grid (see the file's design note).
class TauSpec {
public:
    enum class Kind { octave, decade, per_decade, all, list };

    /// m = 1, 2, 4, ... (the default).
    static TauSpec octave() { return TauSpec(Kind::octave); }
    /// m = 1, 2, 4, 10, 20, 40, ...
    static TauSpec decade() { return TauSpec(Kind::decade); }
    /// Log-spaced, @p points per decade (>= 1), rounded to unique whole m.
    static TauSpec per_decade(int points) {
        ALLANINS_CHECK(points >= 1, "points per decade must be >= 1, got ", points);
        TauSpec s(Kind::per_decade);
        s.points_ = points;
        return s;
    }
    /// Every m from 1 to the largest the statistic allows. Costs O(N^2): meant for short records.
    static TauSpec all() { return TauSpec(Kind::all); }
    /// Explicit averaging times in seconds, each rounded to the nearest whole m = tau / tau0.
    static TauSpec list(std::vector<double> taus_s) {
        TauSpec s(Kind::list);
        s.taus_ = std::move(taus_s);
        return s;
    }

    Kind kind() const { return kind_; }
    int points() const { return points_; }
    const std::vector<double>& taus() const { return taus_; }

private:
    explicit TauSpec(Kind k) : kind_(k) {}
    Kind kind_;
    int points_ = 0;
    std::vector<double> taus_;
};

/// @brief The sorted, unique averaging factors of @p spec, for sample period @p tau0 (s), up to
/// @p max_m (>= 1).
/// @throws invalid_argument for an empty list, a non-finite tau, or a tau outside [tau0/2, max_m tau0].
inline std::vector<std::int64_t> make_grid(const TauSpec& spec, double tau0, std::int64_t max_m) {
    ALLANINS_CHECK(max_m >= 1, "the record is too short for any averaging time (largest m = ", max_m, ")");
    std::vector<std::int64_t> m;
    switch (spec.kind()) {
        case TauSpec::Kind::octave:
            for (std::int64_t k = 1; k <= max_m; k *= 2) m.push_back(k);
            break;
        case TauSpec::Kind::decade:
            for (std::int64_t d = 1; d <= max_m; d *= 10)
                for (std::int64_t f : {1, 2, 4})
                    if (f * d <= max_m) m.push_back(f * d);
            break;
        case TauSpec::Kind::per_decade: {
            const double P = spec.points();
            for (int k = 0;; ++k) {
                const double v = std::round(std::pow(10.0, k / P));
                if (v > static_cast<double>(max_m)) break;
                m.push_back(static_cast<std::int64_t>(v));
            }
            break;
        }
        case TauSpec::Kind::all:
            m.resize(static_cast<std::size_t>(max_m));
            for (std::int64_t k = 0; k < max_m; ++k) m[static_cast<std::size_t>(k)] = k + 1;
            break;
        case TauSpec::Kind::list: {
            ALLANINS_CHECK(!spec.taus().empty(), "the tau list is empty");
            for (std::size_t i = 0; i < spec.taus().size(); ++i) {
                const double tau = spec.taus()[i];
                ALLANINS_CHECK(std::isfinite(tau), "tau[", i, "] is not finite (", tau, ")");
                const double mm = std::round(tau / tau0);
                ALLANINS_CHECK(mm >= 1.0, "tau[", i, "] = ", tau, " s is shorter than half the sample period ",
                               tau0, " s (rounds to m = 0)");
                ALLANINS_CHECK(mm <= static_cast<double>(max_m), "tau[", i, "] = ", tau,
                               " s is beyond the longest averaging time this record allows for the statistic (",
                               static_cast<double>(max_m) * tau0, " s, m = ", max_m, ")");
                m.push_back(static_cast<std::int64_t>(mm));
            }
            break;
        }
    }
    std::sort(m.begin(), m.end());
    m.erase(std::unique(m.begin(), m.end()), m.end());
    return m;
}

}  // namespace allanins
