// Google Benchmark of the Allan core: overlapping Allan deviation over the octave and the
// 100-per-decade grids, N = 1.44e6 (4 h at 100 Hz), 1e7, 8.64e7 (24 h at 1 kHz).
//   cmake -S . -B build/bench -G Ninja -DCMAKE_BUILD_TYPE=Release -DALLANINS_BUILD_BENCH=ON -DALLANINS_NATIVE=ON
//   cmake --build build/bench --target bench_allan && build/bench/bench/bench_allan
#include <benchmark/benchmark.h>

#include <allanins/allan.hpp>

#include <random>

namespace {

const Eigen::VectorXd& samples(Eigen::Index n) {
    static Eigen::VectorXd y;
    if (y.size() != n) {
        y.resize(n);
        std::mt19937_64 gen(1);
        std::normal_distribution<double> g;
        for (Eigen::Index i = 0; i < n; ++i) y[i] = g(gen);
    }
    return y;
}

void run(benchmark::State& state, allanins::Statistic s, const allanins::TauSpec& grid) {
    const Eigen::VectorXd& y = samples(state.range(0));
    for (auto _ : state) {
        auto r = allanins::deviation(s, y, 100.0, allanins::DataType::rate, grid);
        benchmark::DoNotOptimize(r.dev.data());
    }
    state.SetItemsProcessed(state.iterations() * state.range(0));
}

void BM_oadev_octave(benchmark::State& st) { run(st, allanins::Statistic::oadev, allanins::TauSpec::octave()); }
void BM_oadev_100_per_decade(benchmark::State& st) {
    run(st, allanins::Statistic::oadev, allanins::TauSpec::per_decade(100));
}
void BM_mdev_octave(benchmark::State& st) { run(st, allanins::Statistic::mdev, allanins::TauSpec::octave()); }
void BM_ohdev_octave(benchmark::State& st) { run(st, allanins::Statistic::ohdev, allanins::TauSpec::octave()); }

BENCHMARK(BM_oadev_octave)->Arg(1440000)->Arg(10000000)->Arg(86400000)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_oadev_100_per_decade)->Arg(1440000)->Arg(10000000)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_mdev_octave)->Arg(1440000)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ohdev_octave)->Arg(1440000)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
