#include "study/data/tables.h"

#include <algorithm>
#include <cmath>
#include <optional>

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

std::string tText(const CueCell& c) {
  return c.correlation ? num(c.correlation->t, 3) : "-";
}

std::string dfText(const CueCell& c) {
  return c.correlation ? strf("%g", c.correlation->df) : "-";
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
std::string systemCell(const StudySummary& s, std::size_t i, const ExportLabels& l) {
  return (i == 0 || s.cells[i - 1].system != s.cells[i].system) ? l.label(s.cells[i].system) : "";
}

bool blockStarts(const StudySummary& s, std::size_t i) {
  return i == 0 || s.cells[i - 1].system != s.cells[i].system;
}

// Short cue names for the LaTeX tables (a legend in the caption spells them out).
std::string cueAbbreviation(const std::string& cue, const ExportLabels& l) {
  if (cue == "stereo") return "S";
  if (cue == "motion") return "M";
  if (cue == "stereo_motion") return "S+M";
  return latexEscape(l.label(cue));
}

std::string cueLegend(const StudySummary& s, const ExportLabels& l) {
  std::string out;
  for (const char* cue : {"stereo", "motion", "stereo_motion"}) {
    bool present = false;
    for (const CueCell& c : s.cells) present = present || c.cue == cue;
    if (present)
      out += (out.empty() ? "" : "; ") + cueAbbreviation(cue, l) + ": " + latexEscape(l.label(cue));
  }
  return out.empty() ? out : out + ".";
}

std::string latexBegin(const ExportLabels& l, const char* columns) {
  return "% Needs \\usepackage{booktabs}. Written by depthcue study export.\n\\begin{" +
         l.latexFloat +
         "}[tbp]\n\\centering\n\\small\n\\setlength{\\tabcolsep}{3pt}\n\\begin{tabular}{" +
         columns + "}\n\\toprule\n";
}

std::string latexEnd(const ExportLabels& l, const std::string& caption, const char* label) {
  return "\\bottomrule\n\\end{tabular}\n\\caption{" + caption + "}\n\\label{" + label +
         "}\n\\end{" + l.latexFloat + "}\n";
}

// The row that names a system above its cues (and the rule between blocks).
std::string latexSystemRow(const StudySummary& s, std::size_t i, const ExportLabels& l,
                           int columns) {
  if (!blockStarts(s, i)) return "";
  return strf("%s\\multicolumn{%d}{@{}l}{\\textit{%s}} \\\\\n", i == 0 ? "" : "\\midrule\n",
              columns, latexEscape(l.label(s.cells[i].system)).c_str());
}

std::string dashes(std::string t) {
  const std::string dash = "–";
  for (auto p = t.find(dash); p != std::string::npos; p = t.find(dash))
    t.replace(p, dash.size(), "--");
  return t;
}

// Accuracy in thousandths of the unit cube when every value is below 0.1 (the same five
// decimals in a narrower column); else as the Markdown has it.
bool accuracyInThousandths(const StudySummary& s) {
  for (const CueCell& c : s.cells)
    if (c.accuracy && !(std::max({std::fabs(c.accuracy->mean), c.accuracy->sd,
                                  std::fabs(c.accuracy->q1), std::fabs(c.accuracy->q3)}) < 0.1))
      return false;
  return true;
}

std::optional<Descriptive> scaled(const std::optional<Descriptive>& d, double k) {
  if (!d) return d;
  Descriptive out = *d;
  out.mean *= k;
  out.sd *= k;
  out.median *= k;
  out.q1 *= k;
  out.q3 *= k;
  return out;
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

std::string table4Markdown(const StudySummary& s, const ExportLabels& l) {
  const std::string acc = l.label("accuracy"), time = l.label("time");
  std::string out =
      l.titled("accuracy (unit-cube distance) and time (seconds) per system and depth cue.") +
      "\n\n| System | Depth cue | n | " + acc + " mean | SD | Median | Q1–Q3 | " + time +
      " mean | SD | Median | Q1–Q3 |\n|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  for (std::size_t i = 0; i < s.cells.size(); ++i) {
    const CueCell& c = s.cells[i];
    out +=
        strf("| %s | %s | %zu | %s | %s |\n", systemCell(s, i, l).c_str(), l.label(c.cue).c_str(),
             cellN(c), stats(c.accuracy, 5, " | ").c_str(), stats(c.time, 2, " | ").c_str());
  }
  return out + "\n" + footnote(s) + "\n";
}

std::string table4Latex(const StudySummary& s, const ExportLabels& l) {
  const bool milli = accuracyInThousandths(s);
  std::string out = latexBegin(l, "@{}lrrrrrrrrr@{}");
  out += strf(" & & \\multicolumn{4}{c}{%s%s} & \\multicolumn{4}{c}{%s (s)} \\\\\n",
              latexEscape(l.label("accuracy")).c_str(), milli ? " ($\\times 10^{-3}$)" : "",
              latexEscape(l.label("time")).c_str());
  out +=
      "\\cmidrule(lr){3-6}\\cmidrule(l){7-10}\nCue & $n$ & Mean & SD & Median & Q1--Q3 & Mean & SD "
      "& Median & Q1--Q3 \\\\\n\\midrule\n";
  for (std::size_t i = 0; i < s.cells.size(); ++i) {
    const CueCell& c = s.cells[i];
    out += latexSystemRow(s, i, l, 10);
    const std::string acc =
        dashes(stats(milli ? scaled(c.accuracy, 1e3) : c.accuracy, milli ? 2 : 5, " & "));
    out += strf("%s & %zu & %s & %s \\\\\n", cueAbbreviation(c.cue, l).c_str(), cellN(c),
                acc.c_str(), dashes(stats(c.time, 2, " & ")).c_str());
  }
  const std::string caption =
      latexEscape(l.titled(std::string("accuracy (unit-cube distance") +
                           (milli ? ", in thousandths" : "") +
                           ") and time (seconds) per system and depth cue: mean, standard "
                           "deviation (SD), median and quartiles (Q1--Q3).")) +
      " " + cueLegend(s, l) + " " + latexEscape(footnote(s));
  return out + latexEnd(l, caption, "tab:accuracy-time");
}

std::string table5Markdown(const StudySummary& s, const ExportLabels& l) {
  std::string out =
      l.titled(
          "product-moment correlation between time and accuracy per system and depth cue "
          "(significant at p < .05 marked y).") +
      "\n\n| System | Depth cue | n | Pearson r | t | df | p | 95% CI (Fisher z) | Significant |\n"
      "|---|---|---:|---:|---:|---:|---:|---|---|\n";
  for (std::size_t i = 0; i < s.cells.size(); ++i) {
    const CueCell& c = s.cells[i];
    out += strf("| %s | %s | %zu | %s | %s | %s | %s | %s | %s |\n", systemCell(s, i, l).c_str(),
                l.label(c.cue).c_str(), cellN(c), rText(c).c_str(), tText(c).c_str(),
                dfText(c).c_str(), pText(c).c_str(), ciText(c).c_str(), sigText(c).c_str());
  }
  for (const auto& c : s.cells)
    if (!c.correlationSkipped.empty())
      out += strf("\n%s, %s: no correlation (%s).", l.label(c.system).c_str(),
                  l.label(c.cue).c_str(), c.correlationSkipped.c_str());
  return out + "\n";
}

std::string table5Latex(const StudySummary& s, const ExportLabels& l) {
  std::string out = latexBegin(l, "@{}lrrrrrll@{}");
  out += "Cue & $n$ & $r$ & $t$ & df & $p$ & 95\\% CI & Sig. \\\\\n\\midrule\n";
  for (std::size_t i = 0; i < s.cells.size(); ++i) {
    const CueCell& c = s.cells[i];
    out += latexSystemRow(s, i, l, 8);
    std::string p = pText(c);
    if (p.starts_with("<")) p = "$" + p + "$";
    out += strf("%s & %zu & %s & %s & %s & %s & %s & %s \\\\\n", cueAbbreviation(c.cue, l).c_str(),
                cellN(c), rText(c).c_str(), tText(c).c_str(), dfText(c).c_str(), p.c_str(),
                ciText(c).c_str(), sigText(c).c_str());
  }
  const std::string caption =
      latexEscape(l.titled("product-moment correlation between time and accuracy per system "
                           "and depth cue.")) +
      " $r$: Pearson's $r$ with its $t$ statistic and degrees of freedom (df); CI: its 95\\% "
      "confidence interval (Fisher $z$); Sig.: significant at $p < .05$ (y/n). " +
      cueLegend(s, l);
  return out + latexEnd(l, caption, "tab:time-accuracy-correlation");
}

std::string anovaMarkdown(const StudySummary& s, const ExportLabels& l) {
  std::string out =
      l.titled(
          "one-way ANOVA across depth cues, per system, with the repeated-measures "
          "ANOVA where every participant did every cue.") +
      "\n\n"
      "| System | Metric | F | p | η² | Welch F | Welch p | RM F | RM p (GG) | ε (GG) |\n"
      "|---|---|---|---:|---:|---:|---:|---|---:|---:|\n";
  for (const auto& a : s.anovas) {
    if (!a.report) {
      out += strf("| %s | %s | %s | | | | | | | |\n", l.label(a.system).c_str(), a.metric.c_str(),
                  ("not computed: " + a.skipped).c_str());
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
                l.label(a.system).c_str(), a.metric.c_str(), r.oneWay.dfBetween, r.oneWay.dfWithin,
                r.oneWay.f, pCell(r.oneWay.p).c_str(), r.oneWay.etaSquared, welchF.c_str(),
                welchP.c_str(), rmF.c_str(), rmP.c_str(), eps.c_str());
  }
  return out;
}

}  // namespace dc::study
