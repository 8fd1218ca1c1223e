// Speed of the SINS error model on the article's scenario (600 s at 10 ms: 60 000 RK4 steps).
// Targets (issue 4): envelope <= 2 ms, covariance <= 50 ms, 1000 Monte Carlo runs <= 10 s on 2 cores.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <vector>

#include "allanins/error_model.hpp"

namespace {

using namespace allanins;

// The machine is shared: besides mean / median, report the fastest repetition (least disturbed).
double min_of(const std::vector<double>& v) { return *std::min_element(v.begin(), v.end()); }

template <typename T>
void BM_PaperEnvelope(benchmark::State& state) {
    const PaperTrajectory<T> p;
    const SensorErrors<T> s = paper_sensor_errors<T>();
    PropagationOptions<T> opt;  // 600 s, 10 ms, every step stored
    for (auto _ : state) {
        auto r = propagate_envelope(p, s, opt);
        benchmark::DoNotOptimize(r.x.data());
    }
    state.counters["steps"] = double(opt.steps());
}
BENCHMARK_TEMPLATE(BM_PaperEnvelope, double)->Unit(benchmark::kMillisecond)->ComputeStatistics("min", min_of);
BENCHMARK_TEMPLATE(BM_PaperEnvelope, float)->Unit(benchmark::kMillisecond)->ComputeStatistics("min", min_of);

// The same run into a reused result (no allocation, so no first-touch page faults of 4.3 MB per run).
template <typename T>
void BM_PaperEnvelopeReuse(benchmark::State& state) {
    const PaperTrajectory<T> p;
    const SensorErrors<T> s = paper_sensor_errors<T>();
    PropagationOptions<T> opt;
    Propagation<T> r;
    for (auto _ : state) {
        propagate_envelope_into(r, p, s, opt);
        benchmark::DoNotOptimize(r.x.data());
    }
}
BENCHMARK_TEMPLATE(BM_PaperEnvelopeReuse, double)->Unit(benchmark::kMillisecond)->ComputeStatistics("min", min_of);
BENCHMARK_TEMPLATE(BM_PaperEnvelopeReuse, float)->Unit(benchmark::kMillisecond)->ComputeStatistics("min", min_of);

template <typename T>
void BM_PaperCovarianceReuse(benchmark::State& state) {
    const PaperTrajectory<T> p;
    const SensorErrors<T> s = paper_sensor_errors<T>();
    PropagationOptions<T> opt;
    Propagation<T> r;
    for (auto _ : state) {
        propagate_covariance_into(r, p, s, opt);
        benchmark::DoNotOptimize(r.x.data());
    }
}
BENCHMARK_TEMPLATE(BM_PaperCovarianceReuse, double)->Unit(benchmark::kMillisecond)->ComputeStatistics("min", min_of);

template <typename T>
void BM_PaperCovariance(benchmark::State& state) {
    const PaperTrajectory<T> p;
    const SensorErrors<T> s = paper_sensor_errors<T>();
    PropagationOptions<T> opt;
    for (auto _ : state) {
        auto r = propagate_covariance(p, s, opt);
        benchmark::DoNotOptimize(r.x.data());
    }
}
BENCHMARK_TEMPLATE(BM_PaperCovariance, double)->Unit(benchmark::kMillisecond)->ComputeStatistics("min", min_of);
BENCHMARK_TEMPLATE(BM_PaperCovariance, float)->Unit(benchmark::kMillisecond)->ComputeStatistics("min", min_of);

void BM_PaperBudgetEnvelope(benchmark::State& state) {
    const PaperTrajectoryd p;
    const SensorErrorsd s = paper_sensor_errors<double>();
    Eigen::VectorXd times(6);
    times << 100, 200, 300, 400, 500, 600;
    for (auto _ : state) {
        auto b = error_budget(p, s, PropagationOptionsd{}, PropagationMode::envelope, times);
        benchmark::DoNotOptimize(b.total.data());
    }
}
BENCHMARK(BM_PaperBudgetEnvelope)->Unit(benchmark::kMillisecond)->ComputeStatistics("min", min_of);

// Envelope over a time-varying trajectory (trajectory sampled at every RK4 stage), by duration.
void BM_TurnEnvelope(benchmark::State& state) {
    const CoordinatedTurnTrajectory<double> turn(200, 0.05);
    SensorErrorsd s = paper_sensor_errors<double>();
    s.accel_scale_factor_input = ScaleFactorInput::specific_force;
    PropagationOptionsd opt;
    opt.t_end = double(state.range(0));
    for (auto _ : state) {
        auto r = propagate_envelope(turn, s, opt);
        benchmark::DoNotOptimize(r.x.data());
    }
    state.SetItemsProcessed(state.iterations() * std::int64_t(opt.steps()));
}
BENCHMARK(BM_TurnEnvelope)->Arg(60)->Arg(600)->Arg(3600)->Unit(benchmark::kMillisecond)->ComputeStatistics("min", min_of);

// 1000 Monte Carlo runs of the paper scenario (OpenMP over runs when enabled).
void BM_PaperMonteCarlo(benchmark::State& state) {
    const PaperTrajectoryd p;
    const SensorErrorsd s = paper_sensor_errors<double>();
    Eigen::VectorXd times(2);
    times << 100, 600;
    for (auto _ : state) {
        auto mc = monte_carlo(p, s, PropagationOptionsd{}, std::size_t(state.range(0)), 2018u, times);
        benchmark::DoNotOptimize(mc.sigma.data());
    }
}
BENCHMARK(BM_PaperMonteCarlo)->Arg(1000)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

}  // namespace
