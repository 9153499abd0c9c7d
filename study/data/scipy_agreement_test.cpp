// Agreement with scipy on random data, the comparison run here: the test writes a CSV, runs
// python3 with scipy.stats on it, and compares to 1e-10 relative (skips without scipy).
#include <unistd.h>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "study/data/anova.h"
#include "study/data/correlation.h"
#include "study/data/csv.h"
#include "study/data/grouping.h"
#include "study/data/posthoc.h"
#include "study/data/studentized_range.h"

namespace dc::study {
namespace {

namespace fs = std::filesystem;

const char* kScript = R"PY(
import csv, json, sys
from scipy import stats
rows = list(csv.DictReader(open(sys.argv[1])))
names = []
for r in rows:
    if r["group"] not in names: names.append(r["group"])
groups = [[float(r["value"]) for r in rows if r["group"] == g] for g in names]
x = [float(r["x"]) for r in rows]; y = [float(r["y"]) for r in rows]
out = {}
f = stats.f_oneway(*groups); out["F"] = f.statistic; out["p"] = f.pvalue
pr = stats.pearsonr(x, y); ci = pr.confidence_interval(0.95)
out["r"] = pr.statistic; out["r_p"] = pr.pvalue; out["ci"] = [ci.low, ci.high]
t = stats.tukey_hsd(*groups)
out["tukey_p"] = [t.pvalue[a][b] for a in range(len(groups)) for b in range(a + 1, len(groups))]
w = stats.ttest_ind(groups[0], groups[1], equal_var=False); out["welch_t"] = w.statistic
n = min(len(g) for g in groups)
pt = stats.ttest_rel(groups[0][:n], groups[1][:n]); out["paired_t"] = pt.statistic
out["paired_p"] = pt.pvalue
out["q_sf"] = [stats.studentized_range.sf(q, k, df) for (q, k, df) in
               [(3.1, 3, 12), (4.5, 6, 40), (2.2, 2, 7), (5.0, 4, 200)]]
import numpy as np
# Repeated measures on the first n values of each group (subjects x 4 conditions), computed
# independently: Box's (1954) epsilon from the covariance matrix, W from QR contrasts.
X = np.array([g[:n] for g in groups]).T
ns, k = X.shape
gm = X.mean(); ss_c = ns * ((X.mean(0) - gm) ** 2).sum(); ss_s = k * ((X.mean(1) - gm) ** 2).sum()
ss_e = ((X - gm) ** 2).sum() - ss_c - ss_s
F = (ss_c / (k - 1)) / (ss_e / ((ns - 1) * (k - 1)))
S = np.cov(X, rowvar=False)
sbar = S.mean(); sd = np.trace(S) / k; srow = S.mean(1)
eps = k**2 * (sd - sbar)**2 / ((k - 1) * ((S**2).sum() - 2 * k * (srow**2).sum() + k**2 * sbar**2))
D = np.diff(np.eye(k), axis=0).T            # successive differences, k x (k-1)
Q, _ = np.linalg.qr(D)                      # orthonormal basis of the same contrast space
T = Q.T @ S @ Q
p = k - 1
W = np.linalg.det(T) / (np.trace(T) / p) ** p
out["rm_F"] = F; out["rm_p"] = stats.f.sf(F, k - 1, (ns - 1) * (k - 1))
out["rm_eps_gg"] = eps; out["rm_p_gg"] = stats.f.sf(F, eps * (k - 1), eps * (ns - 1) * (k - 1))
out["rm_mauchly_w"] = W
json.dump(out, sys.stdout)
)PY";

std::string findScipyPython() {
  for (const char* py : {"python3", "/usr/bin/python3"}) {
    const std::string cmd = std::string(py) + " -c 'import scipy.stats' >/dev/null 2>&1";
    if (std::system(cmd.c_str()) == 0) return py;
  }
  return {};
}

std::string runCapture(const std::string& cmd) {
  std::string out;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return out;
  char buf[4096];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;) out.append(buf, n);
  pclose(p);
  return out;
}

void expectRel(double ours, double theirs, double tol, const char* what) {
  EXPECT_LE(std::fabs(ours - theirs), tol * std::fabs(theirs))
      << what << ": ours " << ours << " scipy " << theirs;
}

TEST(ScipyAgreement, RandomDataTo1e10) {
  // F and p of the one-way ANOVA, r, its p and CI, Tukey p, Welch and paired t, the
  // studentized range tail, and the 4-condition repeated-measures F, GG epsilon, corrected p
  // and Mauchly's W (numpy, other formulas) agree with scipy to 1e-10 relative.
  const std::string py = findScipyPython();
  if (py.empty()) GTEST_SKIP() << "python3 with scipy not found (Debian: python3-scipy)";
  const fs::path dir = fs::temp_directory_path() / ("dc_scipy_" + std::to_string(getpid()));
  fs::create_directories(dir);
  const fs::path csvPath = dir / "data.csv", pyPath = dir / "compare.py";
  std::ofstream(pyPath) << kScript;
  std::mt19937_64 rng(20261212);
  std::normal_distribution<double> noise(0.0, 1.0);
  {
    std::ofstream csv(csvPath);
    csv << "group,value,x,y\n";
    const int sizes[] = {23, 31, 27, 40};
    const double shift[] = {10.0, 10.4, 9.7, 10.9};
    for (int g = 0; g < 4; ++g)
      for (int i = 0; i < sizes[g]; ++i) {
        const double x = 50.0 + 10.0 * noise(rng);
        const double y = 0.03 * x + noise(rng);
        char line[160];
        std::snprintf(line, sizeof line, "g%d,%.17g,%.17g,%.17g\n", g, shift[g] + noise(rng), x, y);
        csv << line;
      }
  }
  const std::string json = runCapture(py + " " + pyPath.string() + " " + csvPath.string());
  auto ref = nlohmann::json::parse(json, nullptr, false);
  ASSERT_FALSE(ref.is_discarded()) << "scipy script output: " << json;

  auto table = readCsv(csvPath.string());
  ASSERT_TRUE(table) << table.error().str();
  auto column = [&](const char* name) {
    auto d = table->decimals(*table->column(name));
    return shiftDecimals(*d).values;
  };
  const auto value = column("value"), x = column("x"), y = column("y");
  std::vector<std::string_view> labels;
  for (std::size_t r = 0; r < table->rows(); ++r) labels.push_back(table->cell(r, 0));
  const Groups g = groupBy(labels, value);

  auto a = oneWayAnova(g.values);
  ASSERT_TRUE(a);
  expectRel(a->f, ref["F"], 1e-10, "F");
  expectRel(a->p.p, ref["p"], 1e-10, "p");
  auto p = pearson(x, y);
  ASSERT_TRUE(p);
  expectRel(p->r, ref["r"], 1e-10, "r");
  expectRel(p->p.p, ref["r_p"], 1e-10, "r p");
  expectRel(p->ciLow, ref["ci"][0], 1e-10, "ci low");
  expectRel(p->ciHigh, ref["ci"][1], 1e-10, "ci high");
  auto t = tukeyHsd(g.values);
  ASSERT_TRUE(t);
  for (std::size_t i = 0; i < t->size(); ++i)
    // scipy integrates the range distribution to an absolute 1e-11 or so; small Tukey p
    // agree to ~1e-10 of themselves, so allow 1e-9 here (our own quadrature: see above).
    expectRel((*t)[i].p.p, ref["tukey_p"][i], 1e-9, "Tukey p");
  auto w = welchAnova(std::vector<std::vector<double>>{g.values[0], g.values[1]});
  ASSERT_TRUE(w);
  const double welchT = ref["welch_t"];
  expectRel(w->f, welchT * welchT, 1e-10, "Welch F = t^2");
  const std::size_t n =
      std::min({g.values[0].size(), g.values[1].size(), g.values[2].size(), g.values[3].size()});
  std::vector<std::vector<double>> paired(n);
  for (std::size_t i = 0; i < n; ++i) paired[i] = {g.values[0][i], g.values[1][i]};
  auto rm = repeatedMeasuresAnova(paired);
  ASSERT_TRUE(rm);
  const double pairedT = ref["paired_t"];
  expectRel(rm->f, pairedT * pairedT, 1e-10, "RM F = paired t^2");
  expectRel(rm->p.p, ref["paired_p"], 1e-10, "RM p = paired p");
  std::vector<std::vector<double>> matrix(n);
  for (std::size_t i = 0; i < n; ++i)
    for (int c = 0; c < 4; ++c) matrix[i].push_back(g.values[c][i]);
  auto rm4 = repeatedMeasuresAnova(matrix);
  ASSERT_TRUE(rm4) << rm4.error().str();
  expectRel(rm4->f, ref["rm_F"], 1e-10, "RM F (4 conditions)");
  expectRel(rm4->p.p, ref["rm_p"], 1e-10, "RM p");
  expectRel(rm4->epsilonGG, ref["rm_eps_gg"], 1e-10, "Greenhouse-Geisser epsilon (Box's form)");
  expectRel(rm4->pGG.p, ref["rm_p_gg"], 1e-10, "GG-corrected p");
  expectRel(rm4->mauchlyW, ref["rm_mauchly_w"], 1e-10, "Mauchly W (QR contrasts)");
  const double qs[][3] = {{3.1, 3, 12}, {4.5, 6, 40}, {2.2, 2, 7}, {5.0, 4, 200}};
  for (int i = 0; i < 4; ++i)
    expectRel(studentizedRangeSf(qs[i][0], static_cast<int>(qs[i][1]), qs[i][2]), ref["q_sf"][i],
              1e-10, "studentized range sf");
  fs::remove_all(dir);
}

}  // namespace
}  // namespace dc::study
