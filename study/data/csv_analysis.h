// From a tidy CSV to the inputs of the tests: a value column grouped by a label column (and
// by subject), or two numeric columns paired row by row, values shifted by an exact decimal
// offset. Errors name the file (and line, for a bad cell).
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "study/data/csv.h"
#include "study/data/grouping.h"
#include "study/data/stats_report.h"

namespace dc::study {

struct GroupedColumn {
  Groups groups;        // shifted values
  double offset = 0.0;  // add back for location statistics
  std::string offsetText;
  std::optional<SubjectMatrix> subjects;
};

[[nodiscard]] Result<GroupedColumn> groupedColumn(const CsvTable& table, std::string_view group,
                                                  std::string_view value,
                                                  std::optional<std::string_view> subject = {});

struct PairedColumns {
  std::vector<double> x, y;  // each shifted by its own offset (r is shift-invariant)
};
[[nodiscard]] Result<PairedColumns> pairedColumns(const CsvTable& table, std::string_view x,
                                                  std::string_view y);

// The whole `stats anova` / `stats pearson` analysis of a table; errors carry the file.
[[nodiscard]] Result<AnovaReport> anovaFromCsv(const CsvTable& table, std::string_view group,
                                               std::string_view value,
                                               std::optional<std::string_view> subject = {});
[[nodiscard]] Result<Pearson> pearsonFromCsv(const CsvTable& table, std::string_view x,
                                             std::string_view y);

}  // namespace dc::study
