// Long ("tidy") data to the shapes the tests need: values by group, and a subject × condition
// matrix for repeated measures.
#pragma once

#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "volume/base/result.h"

namespace dc::study {

struct Groups {
  std::vector<std::string> names;  // in order of first appearance
  std::vector<std::vector<double>> values;
};

// labels[i] is the group of values[i].
[[nodiscard]] Groups groupBy(std::span<const std::string_view> labels,
                             std::span<const double> values);

struct SubjectMatrix {
  std::vector<std::string> subjects;
  std::vector<std::string> conditions;
  std::vector<std::vector<double>> cells;  // [subject][condition]: the mean of its replicates
  std::size_t replicatedCells = 0;         // cells that averaged more than one value
  // Set by callers that hold the exact input (decimal text, csv_analysis.h): the cell means
  // are exactly additive (subject + condition), so the repeated-measures error is exactly 0.
  bool exactlyAdditive = false;
};

// Averages the replicates of each subject × condition. A subject missing a condition is an
// error naming both (repeated measures need complete cases).
[[nodiscard]] Result<SubjectMatrix> subjectMatrix(std::span<const std::string_view> subjects,
                                                  std::span<const std::string_view> conditions,
                                                  std::span<const double> values);

}  // namespace dc::study
