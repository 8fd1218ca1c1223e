// Welch power spectral density (see the design note in spectral.hpp).

#include <algorithm>
#include <climits>
#include <cmath>
#include <complex>
#include <vector>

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

// Periodic Hann window w_i = (1 - cos(2 pi i / L)) / 2.
double hann(Eigen::Index i, Eigen::Index L) {
    return 0.5 - 0.5 * std::cos(2.0 * kPi * static_cast<double>(i) / static_cast<double>(L));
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

WelchLayout welch_layout(Eigen::Index n, Eigen::Index cols, double rate_hz, const WelchOptions& opt) {
    ALLANINS_CHECK(std::isfinite(rate_hz) && rate_hz > 0.0, "rate must be finite and > 0 Hz, got ", rate_hz);
    ALLANINS_CHECK(n >= 2, "welch_psd needs at least 2 samples, got ", n);
    ALLANINS_CHECK(cols >= 1, "welch_psd needs at least one channel, got ", cols);
    ALLANINS_CHECK(std::isfinite(opt.overlap) && opt.overlap >= 0.0 && opt.overlap < 1.0,
                   "overlap must be in [0, 1), got ", opt.overlap);
    const Eigen::Index L = (opt.segment_length == 0) ? default_segment_length(n) : opt.segment_length;
    ALLANINS_CHECK(L >= 2 && L <= n, "segment_length must be in [2, n = ", n, "], got ", opt.segment_length);
    ALLANINS_CHECK(L <= INT_MAX, "segment_length beyond FFTW's int sizes: ", L);
    WelchLayout lay;
    lay.segment_length = L;
    const auto overlap_samples = static_cast<Eigen::Index>(std::llround(opt.overlap * static_cast<double>(L)));
    lay.step = std::max<Eigen::Index>(1, L - overlap_samples);
    lay.segments = 1 + (n - L) / lay.step;
    lay.bins = L / 2 + 1;
    lay.resolution_hz = rate_hz / static_cast<double>(L);
    // Periodic Hann: sum w = L/2, sum w^2 = 3L/8, so the ENBW is 1.5 bins (for L >= 3).
    double sw = 0.0, sw2 = 0.0;
    for (Eigen::Index i = 0; i < L; ++i) {
        const double w = hann(i, L);
        sw += w;
        sw2 += w * w;
    }
    lay.enbw_hz = rate_hz * sw2 / (sw * sw);
    return lay;
}

void welch_psd_view(const ConstStridedView& x, double rate_hz, const WelchOptions& opt, const WelchLayout& lay,
                    double* psd) {
    const Eigen::Index n = x.rows;
    const WelchLayout check = welch_layout(n, x.cols, rate_hz, opt);
    ALLANINS_CHECK(check.segment_length == lay.segment_length && check.bins == lay.bins,
                   "welch_psd: layout does not match the data (", lay.segment_length, " vs ", check.segment_length, ")");
    for (Eigen::Index c = 0; c < x.cols; ++c)
        for (Eigen::Index i = 0; i < n; ++i) {
            const double v = x.data[i * x.row_stride + c * x.col_stride];
            ALLANINS_CHECK(std::isfinite(v), "data must be finite: sample ", i, " of channel ", c, " is ", v);
        }

    const Eigen::Index L = lay.segment_length, nf = lay.bins, step = lay.step, segments = lay.segments;
    std::vector<double> w(static_cast<std::size_t>(L));
    double sum_w2 = 0.0;
    for (Eigen::Index i = 0; i < L; ++i) {
        w[static_cast<std::size_t>(i)] = hann(i, L);
        sum_w2 += w[static_cast<std::size_t>(i)] * w[static_cast<std::size_t>(i)];
    }

    const auto plan = fftw::plan(fftw::Kind::r2c, static_cast<int>(L));
    fftw::Buffer<double> seg(static_cast<std::size_t>(L));
    fftw::Buffer<std::complex<double>> spec(static_cast<std::size_t>(nf));

    const double scale = 1.0 / (rate_hz * sum_w2 * static_cast<double>(segments));
    for (Eigen::Index c = 0; c < x.cols; ++c) {
        const double* col = x.data + c * x.col_stride;
        double* acc = psd + c * nf;
        std::fill(acc, acc + nf, 0.0);
        for (Eigen::Index s = 0; s < segments; ++s) {
            const double* src = col + s * step * x.row_stride;
            for (Eigen::Index i = 0; i < L; ++i) seg[i] = src[i * x.row_stride];
            detrend(seg.data(), L, opt.detrend);
            for (Eigen::Index i = 0; i < L; ++i) seg[i] *= w[static_cast<std::size_t>(i)];
            plan->execute_r2c(seg.data(), spec.data());
            for (Eigen::Index k = 0; k < nf; ++k) acc[k] += std::norm(spec[k]);
        }
        // One-sided: fold the negative frequencies onto the positive ones (not DC, not Nyquist).
        const Eigen::Index last = (L % 2 == 0) ? nf - 1 : nf;
        for (Eigen::Index k = 0; k < nf; ++k) acc[k] *= (k >= 1 && k < last) ? 2.0 * scale : scale;
    }
}

}  // namespace detail
}  // namespace allanins
