// Tidy CSV of trials: one row per trial, the trial_results columns with the display of the
// session's protocol and the station, RFC 4180 quoting. New columns are appended at the end.
#pragma once

#include <ostream>
#include <span>
#include <string>
#include <string_view>

#include "study/data/trial_record.h"
#include "volume/base/result.h"

namespace dc::study {

// The header row's column names, in order.
[[nodiscard]] std::span<const std::string_view> trialCsvColumns();

// Quotes a field when it holds a comma, quote, CR/LF or leading/trailing space.
[[nodiscard]] std::string csvField(std::string_view s);

void writeTrialCsv(std::ostream& out, std::span<const TrialRecord> trials);
[[nodiscard]] Result<void> writeTrialCsvFile(const std::string& path,
                                             std::span<const TrialRecord> trials);

}  // namespace dc::study
