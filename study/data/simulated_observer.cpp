#include "study/data/simulated_observer.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include "volume/base/format.h"

namespace dc::study {
namespace {

// Portable draws: the 53 high bits of mt19937_64 and Box–Muller.
double uniform01(std::mt19937_64& rng) {
  return (static_cast<double>(rng() >> 11) + 0.5) * 0x1.0p-53;  // in (0, 1)
}

double gaussian(std::mt19937_64& rng) {
  const double u = uniform01(rng), v = uniform01(rng);
  return std::sqrt(-2.0 * std::log(u)) * std::cos(2.0 * std::numbers::pi * v);
}

std::uint64_t mix(std::uint64_t a, std::uint64_t b) {
  std::uint64_t z = a * 0x9E3779B97F4A7C15ull + b + 0x632BE59BD9B4E019ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

}  // namespace

CueModel simulatedCueModel(StudySystem system, Cue cue) {
  if (system == StudySystem::kXray) {
    switch (cue) {
      case Cue::kStereo:
        return {0.020, 0.050, 55.0};
      case Cue::kMotion:
        return {0.020, 0.068, 70.0};
      case Cue::kStereoMotion:
        return {0.018, 0.040, 45.0};
    }
  }
  switch (cue) {
    case Cue::kStereo:
      return {0.009, 0.022, 86.0};
    case Cue::kMotion:
      return {0.009, 0.030, 79.0};
    case Cue::kStereoMotion:
      return {0.008, 0.016, 68.0};
  }
  return {};
}

SimulatedObserver::SimulatedObserver(std::uint64_t seed, double timeScale)
    : seed_(seed), timeScale_(timeScale > 0 ? timeScale : 1.0) {
  std::mt19937_64 rng(mix(seed, 0xA5A5));
  timeSkill_ = std::exp(0.20 * gaussian(rng));
  errorSkill_ = std::exp(0.15 * gaussian(rng));
}

std::string SimulatedObserver::describe() const {
  return strf("simulated:seed=%llu", static_cast<unsigned long long>(seed_));
}

std::string SimulatedObserver::feedback() const {
  return strf("simulated observer (seed %llu); no comments",
              static_cast<unsigned long long>(seed_));
}

Result<void> SimulatedObserver::beginTrial(const PlannedTrial& trial,
                                           const std::array<double, 3>& start) {
  std::mt19937_64 rng(mix(seed_, static_cast<std::uint64_t>(trial.index) + 1));
  const CueModel m = simulatedCueModel(trial.system, trial.cue);
  // Log-normal time with the model's mean; practice trials are slower.
  constexpr double kTimeSd = 0.35;
  double t = m.meanTimeS * timeSkill_ * std::exp(kTimeSd * gaussian(rng) - 0.5 * kTimeSd * kTimeSd);
  if (trial.isPractice) t *= 1.25;
  t = std::max(2.0, t) * timeScale_;
  std::array<double, 3> placed{};
  const double sd[3] = {m.lateralSd, m.lateralSd, m.depthSd};
  for (int i = 0; i < 3; ++i) {
    placed[i] = std::clamp(trial.targetUnit[i] + errorSkill_ * sd[i] * gaussian(rng), 0.0, 1.0);
  }
  // A smooth approach with a tremor that fades, then the final placement and the confirm.
  std::vector<CursorAction> actions;
  constexpr int kSteps = 8;
  for (int k = 1; k < kSteps; ++k) {
    const double s = static_cast<double>(k) / kSteps;
    const double ease = s * s * (3.0 - 2.0 * s);
    CursorAction a{CursorAction::Kind::kMoveTo, {}, t * s * 0.9};
    for (int i = 0; i < 3; ++i) {
      const double tremor = 0.01 * (1.0 - s) * gaussian(rng);
      a.value[i] = std::clamp(start[i] + (placed[i] - start[i]) * ease + tremor, 0.0, 1.0);
    }
    actions.push_back(a);
  }
  actions.push_back({CursorAction::Kind::kMoveTo, placed, t * 0.95});
  actions.push_back({CursorAction::Kind::kConfirm, {}, t});
  queue_.reset(std::move(actions));
  return {};
}

}  // namespace dc::study
