// depthcue stats anova|pearson: the study's tests on any tidy CSV; bench stats lives in
// bench/stats.cpp.
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "study/data/csv_analysis.h"
#include "study/data/two_way_analysis.h"
#include "study/run/commands.h"

namespace dc::study::cli {
namespace {

void addWhere(CLI::App* sub, std::vector<std::string>& where) {
  sub->add_option("--where", where,
                  "COLUMN=VALUE: use only the rows whose COLUMN is VALUE (repeatable; values "
                  "of one column are alternatives, different columns must all match)");
}

// A report as JSON (--json) or text on stdout.
template <class Report>
int printReport(const Report& r, bool json) {
  if (json)
    std::printf("%s\n", dumpJson(toJson(r)).c_str());
  else
    std::printf("%s", toText(r).c_str());
  return 0;
}

// The CSV, narrowed to the rows the --where filters select.
Result<CsvTable> selectedTable(const std::string& csv, const std::vector<std::string>& where) {
  auto table = readCsv(csv);
  if (!table) return table;
  std::vector<RowFilter> filters;
  for (const std::string& w : where) {
    auto f = parseRowFilter(w);
    if (!f) return std::unexpected(f.error());
    filters.push_back(std::move(*f));
  }
  return table->where(filters);
}

void registerAnova(CLI::App& stats, Action& selected) {
  struct Opts {
    std::string csv, group, value, subject;
    std::vector<std::string> within, where;
    bool json = false;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* sub = stats.add_subcommand(
      "anova",
      "one-way and Welch ANOVA with Tukey HSD; with --subject also repeated measures "
      "(Mauchly, Greenhouse-Geisser, Huynh-Feldt) and Holm/Bonferroni paired t-tests; with "
      "--within A,B --subject S the two-way repeated-measures ANOVA");
  sub->add_option("--csv", o->csv, "tidy CSV file with a header row")->required();
  auto* group = sub->add_option("--group", o->group, "column naming each row's group (condition)");
  sub->add_option("--within", o->within,
                  "A,B: two within-subject factor columns for the two-way repeated-measures "
                  "ANOVA (needs --subject)")
      ->delimiter(',')
      ->expected(2)
      ->excludes(group);
  sub->add_option("--value", o->value, "numeric column to compare")->required();
  sub->add_option("--subject", o->subject,
                  "column naming the subject, for the within-subject analysis (replicates "
                  "of a subject and condition are averaged)");
  sub->add_flag("--json", o->json,
                "print JSON (keys as in DESIGN.md; inf as \"inf\", NaN as null; labels that "
                "are not UTF-8 get U+FFFD) instead of text");
  addWhere(sub, o->where);
  sub->callback([o, &selected] {
    if (o->within.empty() && o->group.empty())
      throw CLI::ValidationError("--group or --within is required");
    if (!o->within.empty() && o->subject.empty())
      throw CLI::ValidationError("--within needs --subject");
    selected = [o] {
      auto table = selectedTable(o->csv, o->where);
      if (!table) return report(table.error());
      if (!o->within.empty()) {
        auto r = twoWayFromCsv(*table, o->within[0], o->within[1], o->subject, o->value);
        if (!r) return report(r.error());
        return printReport(*r, o->json);
      }
      std::optional<std::string_view> subject;
      if (!o->subject.empty()) subject = o->subject;
      auto r = anovaFromCsv(*table, o->group, o->value, subject);
      if (!r) return report(r.error());
      return printReport(*r, o->json);
    };
  });
}

void registerPearson(CLI::App& stats, Action& selected) {
  struct Opts {
    std::string csv, x, y;
    std::vector<std::string> where;
    bool json = false;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* sub = stats.add_subcommand(
      "pearson", "Pearson correlation with its t test and Fisher-z 95% confidence interval");
  sub->add_option("--csv", o->csv, "tidy CSV file with a header row")->required();
  sub->add_option("--x", o->x, "first numeric column")->required();
  sub->add_option("--y", o->y, "second numeric column")->required();
  sub->add_flag("--json", o->json, "print JSON {r, n, t, df, p, ...} instead of text");
  addWhere(sub, o->where);
  sub->callback([o, &selected] {
    selected = [o] {
      auto table = selectedTable(o->csv, o->where);
      if (!table) return report(table.error());
      auto p = pearsonFromCsv(*table, o->x, o->y);
      if (!p) return report(p.error());
      return printReport(*p, o->json);
    };
  });
}

}  // namespace

void registerStats(Registry& r) {
  CLI::App* stats = r.app.add_subcommand("stats", "statistics on tidy CSV files");
  stats->require_subcommand(1);
  registerAnova(*stats, r.selected);
  registerPearson(*stats, r.selected);
}

}  // namespace dc::study::cli
