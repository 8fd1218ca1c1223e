#pragma once
// FFTW behind one small interface: RAII buffers and plans, plans cached by (kind, size).
//
// Design note. FFTW's planner (plan creation and destruction) is not thread-safe; plan execution is.
// All planner calls go through one mutex. A cached plan is created once with FFTW_ESTIMATE on scratch
// buffers and then run on the caller's arrays through the new-array execute functions, which needs
// arrays with the planning arrays' alignment: every array handed to a plan comes from Buffer (fftw_malloc),
// so that always holds. Plans are shared (std::shared_ptr), so a plan evicted from the cache stays
// valid while a caller still runs it.

#include <complex>
#include <cstddef>
#include <memory>

namespace allanins::detail::fftw {

/// SIMD-aligned array owned through fftw_malloc / fftw_free.
template <typename T>
class Buffer {
public:
    Buffer() = default;
    explicit Buffer(std::size_t n);
    ~Buffer();
    Buffer(Buffer&& o) noexcept : p_(o.p_), n_(o.n_) { o.p_ = nullptr; o.n_ = 0; }
    Buffer& operator=(Buffer&& o) noexcept;
    Buffer(const Buffer&) = delete;
    Buffer& operator=(const Buffer&) = delete;

    T* data() { return p_; }
    const T* data() const { return p_; }
    std::size_t size() const { return n_; }
    T& operator[](std::size_t i) { return p_[i]; }
    const T& operator[](std::size_t i) const { return p_[i]; }

private:
    T* p_ = nullptr;
    std::size_t n_ = 0;
};

extern template class Buffer<double>;
extern template class Buffer<std::complex<double>>;

/// Kind of a 1-D real transform of size n: r2c takes n reals to n/2 + 1 complex; c2r the reverse
/// (unnormalised, so c2r(r2c(x)) = n x; c2r overwrites its input).
enum class Kind { r2c, c2r };

class Plan;

/// The cached plan for (kind, n), n >= 1; created on first use. Thread-safe.
std::shared_ptr<const Plan> plan(Kind kind, int n);

/// An FFTW plan; destroyed (under the planner mutex) when the cache and every user have let go.
class Plan {
public:
    ~Plan();
    Plan(const Plan&) = delete;
    Plan& operator=(const Plan&) = delete;

    int size() const { return n_; }
    Kind kind() const { return kind_; }
    /// r2c: in has n reals, out n/2 + 1 complex. Both from Buffer.
    void execute_r2c(double* in, std::complex<double>* out) const;
    /// c2r: in has n/2 + 1 complex (overwritten), out n reals. Both from Buffer.
    void execute_c2r(std::complex<double>* in, double* out) const;

private:
    friend std::shared_ptr<const Plan> plan(Kind kind, int n);
    Plan(Kind kind, int n, void* p) : kind_(kind), n_(n), p_(p) {}
    Kind kind_;
    int n_;
    void* p_;  // fftw_plan
};

/// The smallest size >= n of the form 2^a 3^b 5^c 7^d (sizes FFTW transforms fastest).
long long good_size(long long n);

}  // namespace allanins::detail::fftw
