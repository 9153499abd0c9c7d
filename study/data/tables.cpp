#include "study/data/tables.h"

#include <cmath>

#include "volume/base/format.h"

namespace dc::study {
namespace {

// Seed 004 Table 4 prints distances with 5 decimals and seconds with 2.
std::string num(double v, int decimals) {
  if (std::isnan(v)) return "NaN";
  return strf("%.*f", decimals, v);
}

std::string stats(const std::optional<Descriptive>& d, int decimals, const char* sep) {
  if (!d) return strf("-%s-%s-%s-", sep, sep, sep);
  return num(d->mean, decimals) + sep + num(d->sd, decimals) + sep + num(d->median, decimals) +
         sep + num(d->q1, decimals) + "–" + num(d->q3, decimals);
}

// A p-value cell: "0.51236" or "< 1e-300".
std::string pCell(const PValue& p) {
  if (p.belowFloor()) return strf("< %.0e", p.bound);
  return std::isnan(p.p) ? "NaN" : strf("%.5g", p.p);
}

std::size_t cellN(const CueCell& c) {
  return c.distance.size();
}

std::string rText(const CueCell& c) {
  return c.correlation ? num(c.correlation->r, 3) : "-";
}

std::string pText(const CueCell& c) {
  if (!c.correlation) return "-";
  const PValue& p = c.correlation->p;
  return p.belowFloor() ? strf("< %.0e", p.bound) : strf("%.5f", p.p);
}

std::string sigText(const CueCell& c) {
  if (!c.correlation) return "n/a";
  return c.correlation->significant() ? "y" : "n";
}

std::string ciText(const CueCell& c) {
  if (!c.correlation || std::isnan(c.correlation->ciLow)) return "-";
  return strf("[%s, %s]", num(c.correlation->ciLow, 3).c_str(),
              num(c.correlation->ciHigh, 3).c_str());
}

// The system name on the first row of its block only, as in the seed.
std::string systemCell(const StudySummary& s, std::size_t i) {
  return (i == 0 || s.cells[i - 1].system != s.cells[i].system) ? systemLabel(s.cells[i].system)
                                                                : "";
}

std::string footnote(const StudySummary& s) {
  return strf("%zu trials; %zu practice trials and %zu with non-finite values left out.", s.trials,
              s.practiceExcluded, s.nonFiniteExcluded);
}

}  // namespace

std::string latexEscape(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&':
      case '%':
      case '$':
      case '#':
      case '_':
      case '{':
      case '}':
        out += '\\';
        out += c;
        break;
      case '~':
        out += "\\textasciitilde{}";
        break;
      case '^':
        out += "\\textasciicircum{}";
        break;
      case '\\':
        out += "\\textbackslash{}";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string table4Markdown(const StudySummary& s) {
  std::string out =
      "Table 4: accuracy (unit-cube distance) and time (seconds) per system and depth cue.\n\n"
      "| System | PDC case | n | Accuracy mean | SD | Median | Q1–Q3 | Time mean | SD | Median | "
      "Q1–Q3 |\n|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  for (std::size_t i = 0; i < s.cells.size(); ++i) {
    const CueCell& c = s.cells[i];
    out += strf("| %s | %s | %zu | %s | %s |\n", systemCell(s, i).c_str(), cueLabel(c.cue).c_str(),
                cellN(c), stats(c.accuracy, 5, " | ").c_str(), stats(c.time, 2, " | ").c_str());
  }
  return out + "\n" + footnote(s) + "\n";
}

std::string table4Latex(const StudySummary& s) {
  std::string out =
      "\\begin{table}[ht]\n\\centering\n\\begin{tabular}{llrrrrrrrrr}\n\\hline\n"
      " & & & \\multicolumn{4}{c}{Accuracy (distance)} & \\multicolumn{4}{c}{Time (seconds)} "
      "\\\\\nSystem & PDC case & $n$ & Mean & Std dev & Median & Q1--Q3 & Mean & Std dev & "
      "Median & Q1--Q3 \\\\\n\\hline\n";
  for (std::size_t i = 0; i < s.cells.size(); ++i) {
    const CueCell& c = s.cells[i];
    if (i > 0 && systemCell(s, i) != "") out += "\\hline\n";
    std::string acc = stats(c.accuracy, 5, " & "), time = stats(c.time, 2, " & ");
    for (auto* t : {&acc, &time}) {
      const std::string dash = "–";
      for (auto p = t->find(dash); p != std::string::npos; p = t->find(dash))
        t->replace(p, dash.size(), "--");
    }
    out += strf("%s & %s & %zu & %s & %s \\\\\n", latexEscape(systemCell(s, i)).c_str(),
                latexEscape(cueLabel(c.cue)).c_str(), cellN(c), acc.c_str(), time.c_str());
  }
  out +=
      "\\hline\n\\end{tabular}\n\\caption{The means and standard deviations of accuracy and "
      "time for the X-ray and volume rendering systems, per depth cue (" +
      latexEscape(footnote(s)) + ")}\n\\label{tab:accuracy-time}\n\\end{table}\n";
  return out;
}

std::string table5Markdown(const StudySummary& s) {
  std::string out =
      "Table 5: product-moment correlation between time and accuracy per system and depth cue "
      "(significant at p < .05 marked y).\n\n"
      "| System | PDC case | n | Pearson r | t | df | p | 95% CI (Fisher z) | Significant |\n"
      "|---|---|---:|---:|---:|---:|---:|---|---|\n";
  for (std::size_t i = 0; i < s.cells.size(); ++i) {
    const CueCell& c = s.cells[i];
    const std::string t = c.correlation ? num(c.correlation->t, 3) : "-";
    const std::string df = c.correlation ? strf("%g", c.correlation->df) : "-";
    out += strf("| %s | %s | %zu | %s | %s | %s | %s | %s | %s |\n", systemCell(s, i).c_str(),
                cueLabel(c.cue).c_str(), cellN(c), rText(c).c_str(), t.c_str(), df.c_str(),
                pText(c).c_str(), ciText(c).c_str(), sigText(c).c_str());
  }
  for (const auto& c : s.cells)
    if (!c.correlationSkipped.empty())
      out += strf("\n%s, %s: no correlation (%s).", systemLabel(c.system).c_str(),
                  cueLabel(c.cue).c_str(), c.correlationSkipped.c_str());
  return out + "\n";
}

std::string table5Latex(const StudySummary& s) {
  std::string out =
      "\\begin{table}[ht]\n\\centering\n\\begin{tabular}{llrrrl}\n\\hline\n"
      "System & PDC case & $n$ & Pearson $r$ & $p$ & Significant \\\\\n\\hline\n";
  for (std::size_t i = 0; i < s.cells.size(); ++i) {
    const CueCell& c = s.cells[i];
    if (i > 0 && systemCell(s, i) != "") out += "\\hline\n";
    std::string p = pText(c);
    if (p.starts_with("<")) p = "$" + p + "$";
    out += strf("%s & %s & %zu & %s & %s & %s \\\\\n", latexEscape(systemCell(s, i)).c_str(),
                latexEscape(cueLabel(c.cue)).c_str(), cellN(c), rText(c).c_str(), p.c_str(),
                sigText(c).c_str());
  }
  out +=
      "\\hline\n\\end{tabular}\n\\caption{Product moment correlation between time and accuracy "
      "for each of the experiment cases. The statistically significant results (at $p < .05$) "
      "are marked.}\n\\label{tab:time-accuracy-correlation}\n\\end{table}\n";
  return out;
}

std::string anovaMarkdown(const StudySummary& s) {
  std::string out =
      "One-way ANOVA across depth cues, per system (as in seed 004), with the repeated-measures "
      "ANOVA where every participant did every cue.\n\n"
      "| System | Metric | F | p | η² | Welch F | Welch p | RM F | RM p (GG) | ε (GG) |\n"
      "|---|---|---|---:|---:|---:|---:|---|---:|---:|\n";
  for (const auto& a : s.anovas) {
    if (!a.report) {
      out += strf("| %s | %s | %s | | | | | | | |\n", systemLabel(a.system).c_str(),
                  a.metric.c_str(), ("not computed: " + a.skipped).c_str());
      continue;
    }
    const AnovaReport& r = *a.report;
    const std::string welchF = r.welch ? strf("%.5g", r.welch->f) : "-";
    const std::string welchP = r.welch ? pCell(r.welch->p) : "-";
    std::string rmF = "-", rmP = "-", eps = "-";
    if (r.repeated) {
      rmF = strf("F(%g, %g) = %.5g", r.repeated->dfConditions, r.repeated->dfError, r.repeated->f);
      rmP = pCell(r.repeated->pGG);
      eps = strf("%.4f", r.repeated->epsilonGG);
    }
    out += strf("| %s | %s | F(%g, %g) = %.5g | %s | %.4f | %s | %s | %s | %s | %s |\n",
                systemLabel(a.system).c_str(), a.metric.c_str(), r.oneWay.dfBetween,
                r.oneWay.dfWithin, r.oneWay.f, pCell(r.oneWay.p).c_str(), r.oneWay.etaSquared,
                welchF.c_str(), welchP.c_str(), rmF.c_str(), rmP.c_str(), eps.c_str());
  }
  return out;
}

}  // namespace dc::study
