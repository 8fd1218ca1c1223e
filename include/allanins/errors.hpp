#pragma once
/// @file
/// @brief The exception thrown for bad input, and the always-on check that throws it.

#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

namespace allanins {

/// @brief Thrown when an argument is invalid: too few samples, tau beyond the record, a rate that is
/// not positive, non-finite data, wrong shape. The message names the offending value.
class invalid_argument : public std::invalid_argument {
public:
    using std::invalid_argument::invalid_argument;
};

namespace detail {

template <typename... Parts>
[[noreturn]] inline void throw_invalid(Parts&&... parts) {
    std::ostringstream os;
    os.precision(17);
    (os << ... << std::forward<Parts>(parts));
    throw invalid_argument(os.str());
}

}  // namespace detail
}  // namespace allanins

/// Always-on argument check: throws allanins::invalid_argument with the streamed message parts.
#define ALLANINS_CHECK(cond, ...)                                   \
    do {                                                            \
        if (!(cond)) ::allanins::detail::throw_invalid(__VA_ARGS__); \
    } while (false)

/// Debug-only check of an internal invariant.
#ifdef NDEBUG
#define ALLANINS_ASSERT(cond) ((void)0)
#else
#include <cassert>
#define ALLANINS_ASSERT(cond) assert(cond)
#endif
