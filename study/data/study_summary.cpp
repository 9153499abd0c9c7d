#include "study/data/study_summary.h"

#include <algorithm>
#include <cmath>
#include <deque>

#include "study/data/export_labels.h"

namespace dc::study {
namespace {

// Seed order: systems X-ray then volume; cues stereo & motion, motion, stereo.
int rank(const std::vector<std::string>& order, const std::string& name) {
  auto it = std::find(order.begin(), order.end(), name);
  return it == order.end() ? static_cast<int>(order.size()) : static_cast<int>(it - order.begin());
}

const std::vector<std::string> kSystems{"xray", "volume"};
const std::vector<std::string> kCues{"stereo_motion", "motion", "stereo"};

void fillCell(CueCell& c) {
  if (!c.distance.empty()) c.accuracy = *describe(c.distance);
  if (!c.timeS.empty()) c.time = *describe(c.timeS);
  auto p = pearson(c.timeS, c.distance);
  if (p)
    c.correlation = *p;
  else
    c.correlationSkipped = p.error().message;
}

SystemAnova systemAnova(const std::string& system, const std::vector<TrialRecord>& trials,
                        bool distance) {
  SystemAnova out{system, distance ? "distance" : "time_s", std::nullopt, {}};
  std::vector<std::string_view> cues, participants;
  std::deque<std::string> subjectKeys;  // stable addresses: the views point into them
  std::vector<double> values;
  for (const auto& t : trials) {
    const double v = distance ? t.distance : t.timeS;
    if (t.system != system || t.isPractice || !std::isfinite(v)) continue;
    cues.push_back(t.cue);
    // Two stations' "P01" are two people (a merged study).
    participants.push_back(subjectKeys.emplace_back(t.subject()));
    values.push_back(v);
  }
  Groups g = groupBy(cues, values);
  // Present the cue groups in seed order.
  std::vector<std::size_t> order(g.names.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](auto a, auto b) {
    return rank(kCues, g.names[a]) < rank(kCues, g.names[b]);
  });
  Groups sorted;
  for (auto i : order) {
    sorted.names.push_back(g.names[i]);
    sorted.values.push_back(g.values[i]);
  }
  // Repeated measures when every participant did every cue; otherwise between-subjects only.
  auto m = subjectMatrix(participants, cues, values);
  std::optional<SubjectMatrix> subjects;
  if (m && m->subjects.size() >= 2) subjects = *m;
  auto r = analyseGroups(sorted, 0.0, subjects ? &*subjects : nullptr);
  if (!r && subjects) r = analyseGroups(sorted, 0.0, nullptr);
  if (r)
    out.report = *r;
  else
    out.skipped = r.error().message;
  if (r && !subjects)
    out.skipped = m ? "repeated measures skipped: fewer than two participants"
                    : "repeated measures skipped: " + m.error().message;
  return out;
}

}  // namespace

std::string systemLabel(const std::string& system) {
  return ExportLabels{}.label(system);
}

std::string cueLabel(const std::string& cue) {
  return ExportLabels{}.label(cue);
}

StudySummary summarizeTrials(const std::vector<TrialRecord>& trials) {
  StudySummary s;
  for (const auto& t : trials) {
    if (t.isPractice) {
      ++s.practiceExcluded;
      continue;
    }
    if (!std::isfinite(t.distance) || !std::isfinite(t.timeS)) {
      ++s.nonFiniteExcluded;
      continue;
    }
    ++s.trials;
    auto it = std::find_if(s.cells.begin(), s.cells.end(), [&](const CueCell& c) {
      return c.system == t.system && c.cue == t.cue;
    });
    if (it == s.cells.end()) {
      s.cells.push_back(CueCell{t.system, t.cue, {}, {}, {}, {}, {}, {}});
      it = s.cells.end() - 1;
    }
    it->distance.push_back(t.distance);
    it->timeS.push_back(t.timeS);
  }
  std::stable_sort(s.cells.begin(), s.cells.end(), [](const CueCell& a, const CueCell& b) {
    const int sa = rank(kSystems, a.system), sb = rank(kSystems, b.system);
    if (sa != sb) return sa < sb;
    if (sa == static_cast<int>(kSystems.size()) && a.system != b.system) return a.system < b.system;
    return rank(kCues, a.cue) < rank(kCues, b.cue);
  });
  for (auto& c : s.cells) fillCell(c);
  std::vector<std::string> systems;
  for (const auto& c : s.cells)
    if (std::find(systems.begin(), systems.end(), c.system) == systems.end())
      systems.push_back(c.system);
  for (const auto& sys : systems) {
    s.anovas.push_back(systemAnova(sys, trials, true));
    s.anovas.push_back(systemAnova(sys, trials, false));
  }
  return s;
}

}  // namespace dc::study
