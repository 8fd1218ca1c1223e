#include "fftw_backend.hpp"

#include <fftw3.h>

#include <map>
#include <mutex>
#include <new>
#include <stdexcept>
#include <utility>

namespace allanins::detail::fftw {

namespace {

// Serialises every call into FFTW's planner. Never destroyed, so plans released during static
// destruction still find it.
std::mutex& planner_mutex() {
    static auto* m = new std::mutex;
    return *m;
}

struct Cache {
    std::mutex mutex;
    std::map<std::pair<Kind, int>, std::shared_ptr<const Plan>> plans;
};

Cache& cache() {
    static auto* c = new Cache;
    return *c;
}

// Plans kept at most; beyond that, plans no caller holds are dropped.
constexpr std::size_t kMaxCachedPlans = 32;

}  // namespace

template <typename T>
Buffer<T>::Buffer(std::size_t n) : n_(n) {
    if (n == 0) return;
    p_ = static_cast<T*>(fftw_malloc(n * sizeof(T)));
    if (p_ == nullptr) throw std::bad_alloc();
}

template <typename T>
Buffer<T>::~Buffer() {
    if (p_ != nullptr) fftw_free(p_);
}

template <typename T>
Buffer<T>& Buffer<T>::operator=(Buffer&& o) noexcept {
    if (this != &o) {
        if (p_ != nullptr) fftw_free(p_);
        p_ = o.p_;
        n_ = o.n_;
        o.p_ = nullptr;
        o.n_ = 0;
    }
    return *this;
}

template class Buffer<double>;
template class Buffer<std::complex<double>>;

std::shared_ptr<const Plan> plan(Kind kind, int n) {
    if (n < 1) throw std::logic_error("allanins: FFT size must be >= 1");
    Cache& c = cache();
    std::lock_guard<std::mutex> cache_lock(c.mutex);
    const auto key = std::make_pair(kind, n);
    if (auto it = c.plans.find(key); it != c.plans.end()) return it->second;

    if (c.plans.size() >= kMaxCachedPlans) {
        for (auto it = c.plans.begin(); it != c.plans.end();) {
            it = (it->second.use_count() == 1) ? c.plans.erase(it) : std::next(it);
        }
    }

    const std::size_t nc = static_cast<std::size_t>(n) / 2 + 1;
    Buffer<double> real(static_cast<std::size_t>(n));
    Buffer<std::complex<double>> cplx(nc);
    fftw_plan p = nullptr;
    {
        std::lock_guard<std::mutex> planner_lock(planner_mutex());
        auto* cp = reinterpret_cast<fftw_complex*>(cplx.data());
        p = (kind == Kind::r2c) ? fftw_plan_dft_r2c_1d(n, real.data(), cp, FFTW_ESTIMATE)
                                : fftw_plan_dft_c2r_1d(n, cp, real.data(), FFTW_ESTIMATE | FFTW_DESTROY_INPUT);
    }
    if (p == nullptr) throw std::runtime_error("allanins: FFTW could not create a plan");
    std::shared_ptr<const Plan> sp(new Plan(kind, n, p));
    c.plans.emplace(key, sp);
    return sp;
}

Plan::~Plan() {
    std::lock_guard<std::mutex> planner_lock(planner_mutex());
    fftw_destroy_plan(static_cast<fftw_plan>(p_));
}

void Plan::execute_r2c(double* in, std::complex<double>* out) const {
    fftw_execute_dft_r2c(static_cast<fftw_plan>(p_), in, reinterpret_cast<fftw_complex*>(out));
}

void Plan::execute_c2r(std::complex<double>* in, double* out) const {
    fftw_execute_dft_c2r(static_cast<fftw_plan>(p_), reinterpret_cast<fftw_complex*>(in), out);
}

long long good_size(long long n) {
    if (n <= 1) return 1;
    long long best = 1;
    while (best < n) best *= 2;  // a power of two always qualifies
    for (long long p7 = 1; p7 < best; p7 *= 7)
        for (long long p5 = p7; p5 < best; p5 *= 5)
            for (long long p3 = p5; p3 < best; p3 *= 3) {
                long long v = p3;
                while (v < n) v *= 2;
                if (v < best) best = v;
            }
    return best;
}

}  // namespace allanins::detail::fftw
