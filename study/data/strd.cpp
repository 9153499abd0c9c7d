#include "study/data/strd.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "volume/base/format.h"
#include "volume/base/input_file.h"

namespace dc::study {
namespace {

constexpr int kFirstDataLine = 61;

Result<std::vector<std::string>> readLines(const std::string& path) {
  auto text = readTextFile(path);
  if (!text) return std::unexpected(text.error());
  std::istringstream in(*text);
  std::vector<std::string> lines;
  std::string line;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    lines.push_back(line);
  }
  return lines;
}

std::vector<std::string> tokens(const std::string& line) {
  std::istringstream ss(line);
  std::vector<std::string> out;
  for (std::string t; ss >> t;) out.push_back(t);
  return out;
}

// The last `count` tokens of a line as numbers.
Result<std::vector<double>> lastNumbers(const std::string& path, const std::string& line,
                                        int lineNo, std::size_t count) {
  auto t = tokens(line);
  if (t.size() < count) return badInput(path, "too few certified values", lineNo);
  std::vector<double> out;
  for (std::size_t i = t.size() - count; i < t.size(); ++i) {
    auto d = parseDecimal(t[i]);
    if (!d) return badInput(path, "certified value '" + t[i] + "' is not a number", lineNo);
    out.push_back(d->approx);
  }
  return out;
}

// The number after `key` on the first header line that contains it.
Result<double> certifiedAfter(const std::string& path, const std::vector<std::string>& lines,
                              const std::string& key) {
  for (int i = 0; i < kFirstDataLine - 1 && i < static_cast<int>(lines.size()); ++i) {
    const auto pos = lines[i].find(key);
    if (pos == std::string::npos) continue;
    auto t = tokens(lines[i].substr(pos + key.size()));
    if (t.empty()) break;
    auto d = parseDecimal(t[0]);
    if (!d) return badInput(path, "certified value '" + t[0] + "' is not a number", i + 1);
    return d->approx;
  }
  return badInput(path, "no certified value '" + key + "' in the header");
}

}  // namespace

Result<StrdAnova> readStrdAnova(const std::string& path) {
  auto lines = readLines(path);
  if (!lines) return std::unexpected(lines.error());
  StrdAnova a;
  bool between = false, within = false;
  for (int i = 0; i < kFirstDataLine - 1 && i < static_cast<int>(lines->size()); ++i) {
    const std::string& l = (*lines)[i];
    if (l.rfind("Between", 0) == 0) {
      auto v = lastNumbers(path, l, i + 1, 4);
      if (!v) return std::unexpected(v.error());
      a.dfBetween = (*v)[0], a.ssBetween = (*v)[1], a.msBetween = (*v)[2], a.f = (*v)[3];
      between = true;
    } else if (l.rfind("Within", 0) == 0) {
      auto v = lastNumbers(path, l, i + 1, 3);
      if (!v) return std::unexpected(v.error());
      a.dfWithin = (*v)[0], a.ssWithin = (*v)[1], a.msWithin = (*v)[2];
      within = true;
    }
  }
  if (!between || !within) return badInput(path, "no certified ANOVA table in the header");
  auto r2 = certifiedAfter(path, *lines, "R-Squared");
  auto sd = certifiedAfter(path, *lines, "Standard Deviation");
  if (!r2) return std::unexpected(r2.error());
  if (!sd) return std::unexpected(sd.error());
  a.rSquared = *r2;
  a.residualSd = *sd;
  for (int i = kFirstDataLine - 1; i < static_cast<int>(lines->size()); ++i) {
    auto t = tokens((*lines)[i]);
    if (t.empty()) continue;
    auto v = t.size() == 2 ? parseDecimal(t[1]) : std::nullopt;
    if (!v) return badInput(path, "expected 'treatment response'", i + 1);
    std::size_t g = 0;
    while (g < a.treatments.size() && a.treatments[g] != t[0]) ++g;
    if (g == a.treatments.size()) {
      a.treatments.push_back(t[0]);
      a.groups.emplace_back();
    }
    a.groups[g].push_back(*v);
  }
  if (a.groups.empty()) return badInput(path, "no data from line 61");
  return a;
}

Result<StrdUnivariate> readStrdUnivariate(const std::string& path) {
  auto lines = readLines(path);
  if (!lines) return std::unexpected(lines.error());
  StrdUnivariate u;
  auto mean = certifiedAfter(path, *lines, "ybar:");
  auto sd = certifiedAfter(path, *lines, " s:");
  auto r1 = certifiedAfter(path, *lines, "r(1):");
  if (!mean) return std::unexpected(mean.error());
  if (!sd) return std::unexpected(sd.error());
  if (!r1) return std::unexpected(r1.error());
  u.mean = *mean, u.sd = *sd, u.autocorrelation = *r1;
  for (int i = kFirstDataLine - 1; i < static_cast<int>(lines->size()); ++i) {
    auto t = tokens((*lines)[i]);
    if (t.empty()) continue;
    auto v = t.size() == 1 ? parseDecimal(t[0]) : std::nullopt;
    if (!v) return badInput(path, "expected one value", i + 1);
    u.values.push_back(*v);
  }
  if (u.values.empty()) return badInput(path, "no data from line 61");
  return u;
}

std::vector<std::vector<double>> groupValues(const StrdAnova& a, bool exact) {
  std::vector<Decimal> all;
  for (const auto& g : a.groups) all.insert(all.end(), g.begin(), g.end());
  std::vector<double> flat(all.size());
  if (exact) {
    flat = shiftDecimals(all).values;
  } else {
    for (std::size_t i = 0; i < all.size(); ++i) flat[i] = all[i].approx;
  }
  std::vector<std::vector<double>> out;
  std::size_t at = 0;
  for (const auto& g : a.groups) {
    out.emplace_back(flat.begin() + static_cast<std::ptrdiff_t>(at),
                     flat.begin() + static_cast<std::ptrdiff_t>(at + g.size()));
    at += g.size();
  }
  return out;
}

double logRelativeError(double x, double certified, double digits) {
  if (std::isnan(x)) return 0.0;
  const double err =
      certified == 0.0 ? std::fabs(x) : std::fabs(x - certified) / std::fabs(certified);
  if (err == 0.0) return digits;
  return std::clamp(-std::log10(err), 0.0, digits);
}

}  // namespace dc::study
