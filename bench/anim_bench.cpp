// Track evaluation throughput: how many transforms per second one core gets
// from a 100-key centripetal Catmull-Rom + slerp track, in keys timing and in
// arc-length timing with ease-in-out. Times come from a precomputed random
// array so the branch predictor cannot learn the segment.
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "anim/track.h"

namespace smear::anim {
namespace {

Track MakeTrack(TimingMode timing) {
    std::mt19937_64 rng(0xbe4c0001);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    std::vector<TrackKey> keys;
    for (int i = 0; i < 100; ++i) {
        TrackKey k;
        k.time = 0.1 * i;
        k.position = glm::dvec3(2.0 * i, 3.0 * unit(rng), 3.0 * unit(rng));
        k.rotation = NormalizeOrThrow(Quat(unit(rng), unit(rng), unit(rng), unit(rng)));
        keys.push_back(k);
    }
    TrackSettings settings;
    settings.path = PathKind::Centripetal;
    settings.orientation = OrientationMode::Slerp;
    settings.timing = timing;
    settings.speed.kind = SpeedKind::EaseInOut;
    return Track(std::move(keys), settings);
}

std::vector<double> RandomTimes(const Track& track) {
    std::mt19937_64 rng(0xbe4c0002);
    std::uniform_real_distribution<double> time(track.StartTime(), track.EndTime());
    std::vector<double> times(1 << 16);
    for (double& t : times) t = time(rng);
    return times;
}

void Evaluate(benchmark::State& state, TimingMode timing) {
    const Track track = MakeTrack(timing);
    const std::vector<double> times = RandomTimes(track);
    size_t i = 0;
    for (auto _ : state) {
        benchmark::DoNotOptimize(track.Evaluate(times[i]));
        i = (i + 1) & (times.size() - 1);
    }
    state.SetItemsProcessed(state.iterations());
}

void BM_TrackEvaluateKeys(benchmark::State& state) {
    Evaluate(state, TimingMode::Keys);
}
void BM_TrackEvaluateArcLengthEaseInOut(benchmark::State& state) {
    Evaluate(state, TimingMode::ArcLength);
}

BENCHMARK(BM_TrackEvaluateKeys);
BENCHMARK(BM_TrackEvaluateArcLengthEaseInOut);

}  // namespace
}  // namespace smear::anim

BENCHMARK_MAIN();
