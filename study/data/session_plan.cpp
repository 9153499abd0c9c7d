#include "study/data/session_plan.h"

#include <random>

#include <nlohmann/json.hpp>

#include "study/data/latin_square.h"

namespace dc::study {
namespace {

// Deterministic Fisher–Yates (std::shuffle's draws are library-specific).
void shuffle(std::vector<int>& v, std::mt19937_64& rng) {
  for (std::size_t i = v.size(); i > 1; --i) {
    const std::size_t j = rng() % i;
    std::swap(v[i - 1], v[j]);
  }
}

// Feature indices for `count` trials: the features in turn, reshuffled on every pass.
std::vector<int> featureSequence(std::size_t features, int count, bool shuffled,
                                 std::mt19937_64& rng) {
  std::vector<int> out;
  std::vector<int> pass(features);
  while (static_cast<int>(out.size()) < count) {
    for (std::size_t i = 0; i < features; ++i) pass[i] = static_cast<int>(i);
    if (shuffled) shuffle(pass, rng);
    for (int f : pass) {
      if (static_cast<int>(out.size()) == count) break;
      out.push_back(f);
    }
  }
  return out;
}

}  // namespace

Result<SessionPlan> makeSessionPlan(const Protocol& pr, int participantNumber) {
  if (participantNumber < 1) return badInput(pr.file, "participant number must be ≥ 1");
  SessionPlan plan;
  plan.participantNumber = participantNumber;
  for (const auto& s : pr.systems) plan.systemOrder.push_back(s.system);
  std::vector<const SystemSpec*> systems;
  for (const auto& s : pr.systems) systems.push_back(&s);
  if (pr.counterbalancing.systemOrder == SystemOrder::kAlternate && participantNumber % 2 == 0) {
    std::reverse(systems.begin(), systems.end());
    std::reverse(plan.systemOrder.begin(), plan.systemOrder.end());
  }
  std::vector<int> order(pr.cues.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  if (pr.counterbalancing.cueOrder == CueOrder::kLatinSquare) {
    order = conditionOrder(static_cast<int>(pr.cues.size()), participantNumber);
  }
  for (int c : order) plan.cueOrder.push_back(pr.cues[c]);
  std::mt19937_64 rng(pr.counterbalancing.seed * 0x9E3779B97F4A7C15ull +
                      static_cast<std::uint64_t>(participantNumber));
  int index = 0;
  for (const SystemSpec* sys : systems) {
    const DatasetSpec* ds = pr.dataset(sys->dataset);
    if (!ds || ds->features.empty()) {
      return badInput(pr.file, "data set \"" + sys->dataset + "\" has no feature points");
    }
    for (const FeaturePoint& f : ds->features) {
      if (!f.unitKnown)
        return badInput(pr.file, "feature \"" + f.id + "\" of data set \"" + ds->id +
                                     "\": voxel coordinates not yet placed in the data set");
    }
    for (Cue cue : plan.cueOrder) {
      const int practice = pr.trials.practicePerCondition;
      const int total = practice + pr.trials.perCondition;
      const auto seq =
          featureSequence(ds->features.size(), total, pr.counterbalancing.shuffleFeatures, rng);
      for (int k = 0; k < total; ++k) {
        const FeaturePoint& f = ds->features[seq[k]];
        plan.trials.push_back(
            PlannedTrial{index++, sys->system, cue, k < practice, ds->id, f.id, f.unit});
      }
    }
  }
  return plan;
}

std::string planToJson(const SessionPlan& plan) {
  nlohmann::json j;
  j["participant_number"] = plan.participantNumber;
  for (auto s : plan.systemOrder) j["system_order"].push_back(toString(s));
  for (auto c : plan.cueOrder) j["cue_order"].push_back(toString(c));
  j["trials"] = nlohmann::json::array();
  for (const auto& t : plan.trials) {
    j["trials"].push_back({{"index", t.index},
                           {"system", toString(t.system)},
                           {"cue", toString(t.cue)},
                           {"practice", t.isPractice},
                           {"dataset", t.dataset},
                           {"feature", t.feature},
                           {"target", t.targetUnit}});
  }
  return j.dump();
}

Result<SessionPlan> planFromJson(const std::string& text) {
  // Written by planToJson; a failure here means the database was altered by hand.
  try {
    const auto j = nlohmann::json::parse(text);
    SessionPlan plan;
    plan.participantNumber = j.at("participant_number").get<int>();
    for (const auto& s : j.at("system_order")) {
      auto sys = parseSystem(s.get<std::string>());
      if (!sys) return makeError(ErrorCode::kDatabase, "stored session plan is damaged");
      plan.systemOrder.push_back(*sys);
    }
    for (const auto& c : j.at("cue_order")) {
      auto cue = parseCue(c.get<std::string>());
      if (!cue) return makeError(ErrorCode::kDatabase, "stored session plan is damaged");
      plan.cueOrder.push_back(*cue);
    }
    for (const auto& t : j.at("trials")) {
      auto sys = parseSystem(t.at("system").get<std::string>());
      auto cue = parseCue(t.at("cue").get<std::string>());
      if (!sys || !cue) return makeError(ErrorCode::kDatabase, "stored session plan is damaged");
      plan.trials.push_back(
          PlannedTrial{t.at("index").get<int>(), *sys, *cue, t.at("practice").get<bool>(),
                       t.at("dataset").get<std::string>(), t.at("feature").get<std::string>(),
                       t.at("target").get<std::array<double, 3>>()});
    }
    return plan;
  } catch (const nlohmann::json::exception& e) {
    return makeError(ErrorCode::kDatabase,
                     std::string("stored session plan is damaged: ") + e.what());
  }
}

}  // namespace dc::study
