#include "study/data/grouping.h"

#include <unordered_map>

#include "study/data/descriptive.h"
#include "volume/base/format.h"

namespace dc::study {
namespace {

// Index of each distinct label, in order of first appearance.
std::vector<std::size_t> indexLabels(std::span<const std::string_view> labels,
                                     std::vector<std::string>& names) {
  std::unordered_map<std::string_view, std::size_t> index;
  std::vector<std::size_t> out(labels.size());
  for (std::size_t i = 0; i < labels.size(); ++i) {
    auto [it, fresh] = index.try_emplace(labels[i], names.size());
    if (fresh) names.emplace_back(labels[i]);
    out[i] = it->second;
  }
  return out;
}

}  // namespace

Groups groupBy(std::span<const std::string_view> labels, std::span<const double> values) {
  Groups g;
  const auto idx = indexLabels(labels, g.names);
  g.values.resize(g.names.size());
  for (std::size_t i = 0; i < idx.size() && i < values.size(); ++i)
    g.values[idx[i]].push_back(values[i]);
  return g;
}

Result<SubjectMatrix> subjectMatrix(std::span<const std::string_view> subjects,
                                    std::span<const std::string_view> conditions,
                                    std::span<const double> values) {
  SubjectMatrix m;
  const auto si = indexLabels(subjects, m.subjects);
  const auto ci = indexLabels(conditions, m.conditions);
  const std::size_t ns = m.subjects.size(), nc = m.conditions.size();
  std::vector<std::vector<double>> cell(ns * nc);
  for (std::size_t i = 0; i < values.size(); ++i) cell[si[i] * nc + ci[i]].push_back(values[i]);
  m.cells.assign(ns, std::vector<double>(nc, 0.0));
  for (std::size_t s = 0; s < ns; ++s)
    for (std::size_t c = 0; c < nc; ++c) {
      const auto& v = cell[s * nc + c];
      if (v.empty())
        return makeError(ErrorCode::kBadInput,
                         strf("subject '%s' has no value for '%s' (repeated measures need "
                              "every subject in every condition)",
                              m.subjects[s].c_str(), m.conditions[c].c_str()));
      if (v.size() > 1) ++m.replicatedCells;
      m.cells[s][c] = accurateMean(v);
    }
  return m;
}

}  // namespace dc::study
