// The dispatched Allan kernels, written once with GCC/Clang vector extensions and compiled once per
// instruction set: detail/allan_kernels.hpp includes this file (no include guard, on purpose) with
//   ALLANINS_SIMD_NS     the namespace of this copy (avx2, avx512)
//   ALLANINS_SIMD_TARGET the target attribute's string ("avx2,fma", "avx512f,avx2,fma")
//   ALLANINS_SIMD_BYTES  the vector width in bytes (32, 64)
// Every function carries the target attribute itself, so a user's program compiled for baseline x86-64
// still compiles them, and runs them only where the CPU has the instructions (detail/simd.hpp).
// Functions only: no lambdas (a lambda would not inherit the attribute).

#if !defined(ALLANINS_SIMD_NS) || !defined(ALLANINS_SIMD_TARGET) || !defined(ALLANINS_SIMD_BYTES)
#error "allan_simd_body.hpp is included by allan_kernels.hpp only"
#endif

namespace ALLANINS_SIMD_NS {

#define ALLANINS_SIMD_FN __attribute__((target(ALLANINS_SIMD_TARGET)))
#define ALLANINS_SIMD_INLINE __attribute__((target(ALLANINS_SIMD_TARGET), always_inline)) inline

using Index = Eigen::Index;
typedef double vd __attribute__((vector_size(ALLANINS_SIMD_BYTES)));
constexpr Index W = ALLANINS_SIMD_BYTES / static_cast<Index>(sizeof(double));

ALLANINS_SIMD_INLINE void load(vd& v, const double* p) { __builtin_memcpy(&v, p, sizeof v); }

ALLANINS_SIMD_INLINE double hsum(const vd& v) {
    double s = 0.0;
    for (Index k = 0; k < W; ++k) s += v[k];
    return s;
}

/// d = u[i+2m] - 2u[i+m] + u[i] (Order 2) or u[i+3m] - 3(u[i+2m] - u[i+m]) - u[i] (Order 3), W lanes at
/// p = u + i, given a = u[i..].
template <int Order>
ALLANINS_SIMD_INLINE void diff(vd& d, const double* p, Index m, const vd& a) {
    vd b, c;
    load(b, p + m);
    load(c, p + 2 * m);
    if constexpr (Order == 2) {
        d = (c - 2.0 * b) + a;
    } else {
        vd e;
        load(e, p + 3 * m);
        d = (e - a) - 3.0 * (c - b);
    }
}

/// The same contract as detail::add_group_sums: adds to out[g] the sum over i < len of the squared
/// @p Order-th difference at averaging factor m[g], the G factors sharing the loads of u[i], each with
/// two vector accumulators.
template <int Order, int G>
ALLANINS_SIMD_INLINE void group_sums(const double* u, Index len, const std::int64_t* m, double* out) {
    vd acc0[G], acc1[G];
    Index mm[G];
    for (int g = 0; g < G; ++g) {
        acc0[g] = acc1[g] = vd{} ;
        mm[g] = static_cast<Index>(m[g]);
    }
    Index i = 0;
    for (; i + 2 * W <= len; i += 2 * W) {
        vd a0, a1;
        load(a0, u + i);
        load(a1, u + i + W);
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC unroll 4
#endif
        for (int g = 0; g < G; ++g) {
            vd d0, d1;
            diff<Order>(d0, u + i, mm[g], a0);
            diff<Order>(d1, u + i + W, mm[g], a1);
            acc0[g] += d0 * d0;
            acc1[g] += d1 * d1;
        }
    }
    for (int g = 0; g < G; ++g) {
        double s = hsum(acc0[g] + acc1[g]);
        const Index k = mm[g];
        for (Index j = i; j < len; ++j) {
            const double d = Order == 2 ? u[j + 2 * k] - 2.0 * u[j + k] + u[j]
                                        : u[j + 3 * k] - 3.0 * (u[j + 2 * k] - u[j + k]) - u[j];
            s += d * d;
        }
        out[g] += s;
    }
}

ALLANINS_SIMD_FN inline void group_sums_2x4(const double* u, Index len, const std::int64_t* m, double* out) {
    group_sums<2, 4>(u, len, m, out);
}
ALLANINS_SIMD_FN inline void group_sums_2x1(const double* u, Index len, const std::int64_t* m, double* out) {
    group_sums<2, 1>(u, len, m, out);
}
ALLANINS_SIMD_FN inline void group_sums_2x3(const double* u, Index len, const std::int64_t* m, double* out) {
    group_sums<2, 3>(u, len, m, out);
}
ALLANINS_SIMD_FN inline void group_sums_2x2(const double* u, Index len, const std::int64_t* m, double* out) {
    group_sums<2, 2>(u, len, m, out);
}
ALLANINS_SIMD_FN inline void group_sums_3x3(const double* u, Index len, const std::int64_t* m, double* out) {
    group_sums<3, 3>(u, len, m, out);
}
ALLANINS_SIMD_FN inline void group_sums_3x2(const double* u, Index len, const std::int64_t* m, double* out) {
    group_sums<3, 2>(u, len, m, out);
}
ALLANINS_SIMD_FN inline void group_sums_3x4(const double* u, Index len, const std::int64_t* m, double* out) {
    group_sums<3, 4>(u, len, m, out);
}
ALLANINS_SIMD_FN inline void group_sums_3x1(const double* u, Index len, const std::int64_t* m, double* out) {
    group_sums<3, 1>(u, len, m, out);
}

/// The same contracts as detail::acf_moments, acf_residual and acf_difference (allan_kernels.hpp), whose
/// scalar tails finish the remainder after the vector loop.
ALLANINS_SIMD_FN inline void acf_moments(const double* x, Index n, double half, double inv, double* out) {
    vd b0{}, b1{}, b2{}, idx;
    for (Index k = 0; k < W; ++k) idx[k] = static_cast<double>(k);
    Index j = 0;
    for (; j + W <= n; j += W) {
        vd v, t;
        load(v, x + j);
        t = (idx + static_cast<double>(j) - half) * inv;
        const vd vt = v * t;
        b0 += v;
        b1 += vt;
        b2 += vt * t;
    }
    out[0] = hsum(b0);
    out[1] = hsum(b1);
    out[2] = hsum(b2);
    acf_moments_tail(x, j, n, half, inv, out);
}

ALLANINS_SIMD_INLINE void acf_poly(vd& e, const double* x, double j, const vd& idx, double half, double inv,
                                   const double* c) {
    vd v, t;
    load(v, x);
    t = (idx + j - half) * inv;
    e = v - (c[0] + t * (c[1] + t * c[2]));
}

ALLANINS_SIMD_FN inline void acf_residual(const double* x, Index n, double half, double inv, const double* c,
                                          double* e, double* out) {
    vd s1{}, s2{}, p{}, idx;
    for (Index k = 0; k < W; ++k) idx[k] = static_cast<double>(k);
    Index j = 0;
    for (; j + W < n; j += W) {
        vd a, b;
        acf_poly(a, x + j, static_cast<double>(j), idx, half, inv, c);
        acf_poly(b, x + j + 1, static_cast<double>(j + 1), idx, half, inv, c);
        __builtin_memcpy(e + j, &a, sizeof a);
        s1 += a;
        s2 += a * a;
        p += a * b;
    }
    out[0] = hsum(s1);
    out[1] = hsum(s2);
    out[2] = hsum(p);  // the pairs (i, i + 1) with i < j are counted
    acf_residual_tail(x, j, n, half, inv, c, e, out);
}

ALLANINS_SIMD_FN inline void acf_difference(const double* x, Index n, double mu, double* y, double* out) {
    vd s2{}, p{};
    Index j = 0;
    for (; j + W + 2 <= n; j += W) {
        vd a, b, c;
        load(a, x + j);
        load(b, x + j + 1);
        load(c, x + j + 2);
        const vd d0 = (b - a) - mu, d1 = (c - b) - mu;
        const vd y0 = b - a;
        __builtin_memcpy(y + j, &y0, sizeof y0);
        s2 += d0 * d0;
        p += d0 * d1;
    }
    out[0] = hsum(s2);
    out[1] = hsum(p);
    acf_difference_tail(x, j, n, mu, y, out);
}

#undef ALLANINS_SIMD_FN
#undef ALLANINS_SIMD_INLINE

}  // namespace ALLANINS_SIMD_NS
