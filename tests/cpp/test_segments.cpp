// Records with gaps (segments.hpp): the combined statistic against a long-double evaluation of the
// definition with the straddling differences left out, the in-place path against the ordinary one, one
// segment against the ungapped call, and the refusals.
#include <gtest/gtest.h>

#include <allanins/segments.hpp>

#include <cmath>
#include <cstdint>
#include <vector>

#include "expect_throw.hpp"
#include "white_rates.hpp"

namespace {

using allanins::DataType;
using allanins::Segment;
using allanins::Statistic;
using allanins::TauSpec;
using allanins_test::white_rates;

// sum over the segment's overlapping Allan terms of (ybar_{j+m} - ybar_j)^2 and their count, from the
// frequency-form definition in long double (ybar_j: the mean of m rates from j)
void allan_terms(const Eigen::VectorXd& y, Segment g, std::int64_t m, long double& sum, std::int64_t& n) {
    std::vector<long double> prefix(static_cast<std::size_t>(g.end - g.begin + 1), 0.0L);
    for (std::int64_t i = g.begin; i < g.end; ++i)
        prefix[static_cast<std::size_t>(i - g.begin + 1)] = prefix[static_cast<std::size_t>(i - g.begin)] + y[i];
    const std::int64_t M = g.end - g.begin;
    for (std::int64_t j = 0; j + 2 * m <= M; ++j, ++n) {
        const long double a = (prefix[static_cast<std::size_t>(j + m)] - prefix[static_cast<std::size_t>(j)]) / m;
        const long double b = (prefix[static_cast<std::size_t>(j + 2 * m)] - prefix[static_cast<std::size_t>(j + m)]) / m;
        sum += (b - a) * (b - a);
    }
}

TEST(Segments, CombinedDeviationIsTheDefinitionWithoutTheStraddlingTerms) {
    const Eigen::VectorXd y = white_rates(20'000, 3);
    // three segments of different lengths, given out of order, with gaps between them; the short one is used
    const std::vector<Segment> segs = {{12'000, 20'000}, {0, 5'000}, {5'100, 5'180}};
    const auto r = allanins::deviation_segments(Statistic::oadev, y, 10.0, segs);
    ASSERT_EQ(r.segments.size(), 3u);
    EXPECT_EQ(r.segments[0].begin, 0);
    EXPECT_EQ(r.segments[2].begin, 12'000);
    EXPECT_EQ(r.result.n_phase, 8'001 + 5'001 + 81);
    // the grid is the octave grid of the longest segment
    EXPECT_EQ(r.result.m.back(), 2048);
    for (std::size_t k = 0; k < r.result.m.size(); ++k) {
        const std::int64_t m = r.result.m[k];
        long double sum = 0.0L;
        std::int64_t n = 0;
        for (const Segment& g : segs) allan_terms(y, g, m, sum, n);
        const auto K = static_cast<Eigen::Index>(k);
        EXPECT_EQ(r.result.n(K, 0), n) << "m " << m;
        const double ref = static_cast<double>(std::sqrt(sum / (2.0L * n)));
        EXPECT_NEAR(r.result.dev(K, 0), ref, 1e-12 * ref) << "m " << m;
        EXPECT_DOUBLE_EQ(r.result.taus[K], static_cast<double>(m) / 10.0);
        EXPECT_LT(r.confidence.dev_lo(K, 0), r.result.dev(K, 0));
        EXPECT_GT(r.confidence.dev_hi(K, 0), r.result.dev(K, 0));
    }
}

TEST(Segments, DegreesOfFreedomAddAndTheLongestSegmentsTypeIsReported) {
    const Eigen::VectorXd y = white_rates(30'000, 5);
    const std::vector<Segment> segs = {{0, 20'000}, {20'500, 30'000}};
    const auto r = allanins::deviation_segments(Statistic::oadev, y, 1.0, segs);
    const auto a = allanins::deviation_with_confidence(Statistic::oadev, y.segment(0, 20'000), 1.0);
    const auto b = allanins::deviation_with_confidence(Statistic::oadev, y.segment(20'500, 9'500), 1.0);
    for (Eigen::Index k = 0; k < static_cast<Eigen::Index>(r.result.m.size()); ++k) {
        const std::int64_t m = r.result.m[static_cast<std::size_t>(k)];
        const bool in_b = k < static_cast<Eigen::Index>(b.result.m.size());
        const double edf_b = in_b ? b.confidence.edf(k, 0) : 0.0;
        EXPECT_NEAR(r.confidence.edf(k, 0), a.confidence.edf(k, 0) + edf_b, 1e-9 * r.confidence.edf(k, 0)) << m;
        // the longer segment has more terms wherever both have terms
        EXPECT_EQ(r.confidence.alpha(k, 0), a.confidence.alpha(k, 0)) << m;
        double lo = 0.0, hi = 0.0;
        allanins::chi2_interval(r.result.dev(k, 0), r.confidence.edf(k, 0), 0.683, lo, hi);
        EXPECT_DOUBLE_EQ(r.confidence.dev_lo(k, 0), lo);
        EXPECT_DOUBLE_EQ(r.confidence.dev_hi(k, 0), hi);
    }
}

TEST(Segments, OneSegmentIsTheUngappedCall) {
    const Eigen::VectorXd y = white_rates(4'096, 8);
    for (Statistic s : {Statistic::oadev, Statistic::adev, Statistic::mdev, Statistic::tdev, Statistic::hdev,
                        Statistic::ohdev}) {
        const auto r = allanins::deviation_segments(s, y, 2.0, {{0, 4'096}}, DataType::rate, TauSpec::per_decade(5));
        const auto w = allanins::deviation_with_confidence(s, y, 2.0, DataType::rate, TauSpec::per_decade(5));
        ASSERT_EQ(r.result.m, w.result.m) << allanins::name(s);
        for (Eigen::Index k = 0; k < w.result.dev.rows(); ++k) {
            EXPECT_NEAR(r.result.dev(k, 0), w.result.dev(k, 0), 1e-14 * w.result.dev(k, 0)) << allanins::name(s);
            EXPECT_EQ(r.result.n(k, 0), w.result.n(k, 0));
            EXPECT_EQ(r.confidence.alpha(k, 0), w.confidence.alpha(k, 0));
            EXPECT_DOUBLE_EQ(r.confidence.edf(k, 0), w.confidence.edf(k, 0));
        }
    }
}

TEST(Segments, InPlaceGivesTheSameResultsAndSeveralChannelsAreIndependent) {
    const Eigen::VectorXd y = white_rates(10'000, 11);
    const std::vector<Segment> segs = {{0, 3'000}, {3'000, 3'010}, {3'200, 10'000}};  // the 10-sample one is left out
    const auto r = allanins::deviation_segments(Statistic::oadev, y, 100.0, segs, DataType::increment);
    ASSERT_EQ(r.segments.size(), 2u);
    std::vector<double> buf(10'001);
    for (Eigen::Index i = 0; i < 10'000; ++i) buf[static_cast<std::size_t>(i + 1)] = y[i];
    const auto p = allanins::deviation_segments_in_place(Statistic::oadev, buf.data(), 10'000, 100.0, segs,
                                                         DataType::increment);
    ASSERT_EQ(p.result.m, r.result.m);
    for (Eigen::Index k = 0; k < r.result.dev.rows(); ++k) {
        EXPECT_DOUBLE_EQ(p.result.dev(k, 0), r.result.dev(k, 0));
        EXPECT_DOUBLE_EQ(p.confidence.edf(k, 0), r.confidence.edf(k, 0));
    }
    // two channels at once: each as alone
    Eigen::MatrixXd two(10'000, 2);
    two.col(0) = y;
    two.col(1) = white_rates(10'000, 12);
    const auto both = allanins::deviation_segments(Statistic::oadev, two, 100.0, segs, DataType::increment);
    const auto second = allanins::deviation_segments(Statistic::oadev, Eigen::VectorXd(two.col(1)), 100.0, segs,
                                                     DataType::increment);
    for (Eigen::Index k = 0; k < r.result.dev.rows(); ++k) {
        EXPECT_DOUBLE_EQ(both.result.dev(k, 0), r.result.dev(k, 0));
        EXPECT_DOUBLE_EQ(both.result.dev(k, 1), second.result.dev(k, 0));
    }
}

TEST(Segments, BadSegmentsAreRefusedByName) {
    const Eigen::VectorXd y = white_rates(1'000, 1);
    auto call = [&](std::vector<Segment> s, std::int64_t min_length = 16) {
        return [&y, s, min_length] {
            allanins::deviation_segments(Statistic::oadev, y, 1.0, s, DataType::rate, TauSpec::octave(), 0.683,
                                         min_length);
        };
    };
    EXPECT_THROW_NAMING(call({{0, 600}, {500, 1'000}}), "[0, 600)", "[500, 1000)", "overlap");
    EXPECT_THROW_NAMING(call({{0, 1'001}}), "[0, 1001)", "1000 samples");
    EXPECT_THROW_NAMING(call({{10, 10}}), "[10, 10)");
    EXPECT_THROW_NAMING(call({{0, 10}, {20, 30}}), "no contiguous segment has 16 samples", "longest has 10");
    EXPECT_THROW_NAMING(call({}), "no segment");
    EXPECT_THROW_NAMING(call({{0, 1'000}}, 1), "min_length must be at least 2");
    std::vector<double> buf(1'001, 0.0);
    EXPECT_THROW_NAMING(([&] {
                            allanins::deviation_segments_in_place(Statistic::oadev, buf.data(), 1'000, 1.0,
                                                                  {{0, 600}, {599, 1'000}});
                        }),
                        "overlap");
}

}  // namespace
