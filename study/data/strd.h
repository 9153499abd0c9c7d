// Readers for NIST StRD reference files (one-way ANOVA and univariate summary statistics):
// the certified values from the header and the data from line 61, values kept as exact
// decimals. LF or CRLF line endings.
#pragma once

#include <string>
#include <vector>

#include "study/data/decimal_parse.h"
#include "volume/base/result.h"

namespace dc::study {

struct StrdAnova {
  std::vector<std::string> treatments;  // in order of first appearance
  std::vector<std::vector<Decimal>> groups;
  double dfBetween = 0, dfWithin = 0;
  double ssBetween = 0, ssWithin = 0, msBetween = 0, msWithin = 0, f = 0;
  double rSquared = 0, residualSd = 0;
};

struct StrdUnivariate {
  std::vector<Decimal> values;
  double mean = 0, sd = 0, autocorrelation = 0;
};

[[nodiscard]] Result<StrdAnova> readStrdAnova(const std::string& path);
// The groups shifted by one exact decimal offset common to all values (shiftDecimals), or,
// with exact = false, each value rounded straight to double (the naive reading, for contrast).
[[nodiscard]] std::vector<std::vector<double>> groupValues(const StrdAnova& a, bool exact = true);
[[nodiscard]] Result<StrdUnivariate> readStrdUnivariate(const std::string& path);

// Log relative error, −log10(|x − c| / |c|) (or −log10|x| when c = 0), capped at `digits`
// (the certified values carry 15 significant digits).
[[nodiscard]] double logRelativeError(double x, double certified, double digits = 15.0);

}  // namespace dc::study
