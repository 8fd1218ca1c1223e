// Welch power spectral density (see the design note in spectral.hpp).

#include <climits>
#include <cmath>
#include <complex>

#include "allanins/spectral.hpp"
#include "fftw_backend.hpp"

namespace allanins {
namespace detail {
namespace {

Eigen::Index default_segment_length(Eigen::Index n) {
    if (n < 8) return n;
    const Eigen::Index target = std::max<Eigen::Index>(8, (2 * n) / 9);
    Eigen::Index L = 8;
    while (2 * L <= target) L *= 2;
    return std::min(L, n);
}

// Removes the mean, or the least-squares line, from x[0..L).
void detrend(double* x, Eigen::Index L, Detrend how) {
    if (how == Detrend::none) return;
    double mean = 0.0;
    for (Eigen::Index i = 0; i < L; ++i) mean += x[i];
    mean /= static_cast<double>(L);
    if (how == Detrend::mean || L < 2) {
        for (Eigen::Index i = 0; i < L; ++i) x[i] -= mean;
        return;
    }
    const double tc = 0.5 * static_cast<double>(L - 1);
    double sxy = 0.0, sxx = 0.0;
    for (Eigen::Index i = 0; i < L; ++i) {
        const double t = static_cast<double>(i) - tc;
        sxy += t * (x[i] - mean);
        sxx += t * t;
    }
    const double slope = sxy / sxx;
    for (Eigen::Index i = 0; i < L; ++i) x[i] -= mean + slope * (static_cast<double>(i) - tc);
}

}  // namespace

PsdResult welch_psd_view(const ConstStridedView& x, double rate_hz, const WelchOptions& opt) {
    ALLANINS_CHECK(std::isfinite(rate_hz) && rate_hz > 0.0, "rate must be finite and > 0 Hz, got ", rate_hz);
    const Eigen::Index n = x.rows;
    ALLANINS_CHECK(n >= 2, "welch_psd needs at least 2 samples, got ", n);
    ALLANINS_CHECK(x.cols >= 1, "welch_psd needs at least one channel, got ", x.cols);
    ALLANINS_CHECK(std::isfinite(opt.overlap) && opt.overlap >= 0.0 && opt.overlap < 1.0,
                   "overlap must be in [0, 1), got ", opt.overlap);
    const Eigen::Index L = (opt.segment_length == 0) ? default_segment_length(n) : opt.segment_length;
    ALLANINS_CHECK(L >= 2 && L <= n, "segment_length must be in [2, n = ", n, "], got ", opt.segment_length);
    ALLANINS_CHECK(L <= INT_MAX, "segment_length beyond FFTW's int sizes: ", L);
    for (Eigen::Index c = 0; c < x.cols; ++c)
        for (Eigen::Index i = 0; i < n; ++i) {
            const double v = x.data[i * x.row_stride + c * x.col_stride];
            ALLANINS_CHECK(std::isfinite(v), "data must be finite: sample ", i, " of channel ", c, " is ", v);
        }

    const Eigen::Index overlap_samples = static_cast<Eigen::Index>(std::llround(opt.overlap * static_cast<double>(L)));
    const Eigen::Index step = std::max<Eigen::Index>(1, L - overlap_samples);
    const Eigen::Index segments = 1 + (n - L) / step;
    const Eigen::Index nf = L / 2 + 1;

    // Periodic Hann window: w_i = (1 - cos(2 pi i / L)) / 2.
    Eigen::VectorXd w(L);
    for (Eigen::Index i = 0; i < L; ++i) w[i] = 0.5 - 0.5 * std::cos(2.0 * kPi * static_cast<double>(i) / static_cast<double>(L));
    const double sum_w = w.sum();
    const double sum_w2 = w.squaredNorm();

    const auto plan = fftw::plan(fftw::Kind::r2c, static_cast<int>(L));
    fftw::Buffer<double> seg(static_cast<std::size_t>(L));
    fftw::Buffer<std::complex<double>> spec(static_cast<std::size_t>(nf));

    PsdResult r;
    r.segment_length = L;
    r.segments = segments;
    r.resolution_hz = rate_hz / static_cast<double>(L);
    r.enbw_hz = rate_hz * sum_w2 / (sum_w * sum_w);
    r.freq = Eigen::VectorXd::LinSpaced(nf, 0.0, static_cast<double>(nf - 1)) * r.resolution_hz;
    r.psd = Eigen::MatrixXd::Zero(nf, x.cols);

    const double scale = 1.0 / (rate_hz * sum_w2 * static_cast<double>(segments));
    for (Eigen::Index c = 0; c < x.cols; ++c) {
        const double* col = x.data + c * x.col_stride;
        auto acc = r.psd.col(c);
        for (Eigen::Index s = 0; s < segments; ++s) {
            const double* src = col + s * step * x.row_stride;
            for (Eigen::Index i = 0; i < L; ++i) seg[i] = src[i * x.row_stride];
            detrend(seg.data(), L, opt.detrend);
            for (Eigen::Index i = 0; i < L; ++i) seg[i] *= w[i];
            plan->execute_r2c(seg.data(), spec.data());
            for (Eigen::Index k = 0; k < nf; ++k) acc[k] += std::norm(spec[k]);
        }
        acc *= scale;
        // One-sided: fold the negative frequencies onto the positive ones (not DC, not Nyquist).
        const Eigen::Index last = (L % 2 == 0) ? nf - 1 : nf;
        for (Eigen::Index k = 1; k < last; ++k) acc[k] *= 2.0;
    }
    return r;
}

}  // namespace detail
}  // namespace allanins
