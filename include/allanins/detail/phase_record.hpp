#pragma once
// The buffer that holds one channel's normalised phase record (see allan.hpp).
//
// A record of a day at 100 Hz is 70 MB. std::vector<double> would zero it before it is written (a
// pass over memory for nothing), and the kernel would map it in 4 KiB pages, one page fault each: on
// the machines this was measured on, faulting in 80 MB cost about 40 ms, more than the Allan sweep
// itself. So the record uses an allocator that leaves doubles uninitialised and, on Linux, asks for
// transparent huge pages for the whole 2 MiB pages inside a large block (a hint: where THP is off,
// nothing changes; no memory is added to the block for it).

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <new>
#include <utility>
#include <vector>

#include "allanins/errors.hpp"

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace allanins::detail {

template <typename T>
struct PhaseAllocator {
    using value_type = T;
    static constexpr std::size_t kHugePage = std::size_t{2} << 20;

    PhaseAllocator() noexcept = default;
    template <typename U>
    PhaseAllocator(const PhaseAllocator<U>&) noexcept {}

    T* allocate(std::size_t n) {
        if (n > static_cast<std::size_t>(-1) / sizeof(T)) {
#if ALLANINS_HAS_EXCEPTIONS
            throw std::bad_array_new_length();
#else
            std::abort();  // as operator new does without exceptions
#endif
        }
        const std::size_t bytes = n * sizeof(T);
        T* p = static_cast<T*>(::operator new(bytes));
#if defined(__linux__) && defined(MADV_HUGEPAGE)
        // the whole huge pages inside the block (no memory beyond what was asked for)
        const auto lo = (reinterpret_cast<std::uintptr_t>(p) + kHugePage - 1) / kHugePage * kHugePage;
        const auto hi = (reinterpret_cast<std::uintptr_t>(p) + bytes) / kHugePage * kHugePage;
        if (hi >= lo + 2 * kHugePage) (void)::madvise(reinterpret_cast<void*>(lo), hi - lo, MADV_HUGEPAGE);
#endif
        return p;
    }

    void deallocate(T* p, std::size_t) noexcept { ::operator delete(p); }

    /// Default-initialisation: a double is left as it is (every element is written before it is read).
    template <typename U>
    void construct(U* p) noexcept {
        ::new (static_cast<void*>(p)) U;
    }
    template <typename U, typename... Args>
    void construct(U* p, Args&&... args) {
        ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
    }

    friend bool operator==(const PhaseAllocator&, const PhaseAllocator&) noexcept { return true; }
    friend bool operator!=(const PhaseAllocator&, const PhaseAllocator&) noexcept { return false; }
};

/// One channel's normalised phase record.
using PhaseRecord = std::vector<double, PhaseAllocator<double>>;

/// A read-only view of a phase record held elsewhere: a PhaseRecord, or a caller's buffer that was
/// integrated in place (deviation_in_place()). It has what the sweeps and the noise identification read
/// of a record: data(), size() and [].
struct PhaseView {
    const double* p = nullptr;
    std::size_t n = 0;
    PhaseView(const double* data, std::size_t size) noexcept : p(data), n(size) {}
    PhaseView(const PhaseRecord& u) noexcept : p(u.data()), n(u.size()) {}  // NOLINT: implicit on purpose
    const double* data() const noexcept { return p; }
    std::size_t size() const noexcept { return n; }
    double operator[](std::size_t i) const noexcept { return p[i]; }
};

}  // namespace allanins::detail
