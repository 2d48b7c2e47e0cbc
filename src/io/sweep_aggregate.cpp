#include "io/sweep_aggregate.hpp"

#include <cmath>

#include "analysis/repeat_statistics.hpp"
#include "core/assert.hpp"
#include "io/files.hpp"

namespace talus::io {
namespace {

std::string number(double v) {
  return std::isfinite(v) ? format_double(v) : std::string{};
}

}  // namespace

std::string csv_cell(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string sweep_aggregate_csv(const SweepPlan& plan, const std::vector<std::string>& figures,
                                const std::vector<CaseFigures>& cases) {
  TALUS_ASSERT(cases.size() == plan.cases.size());
  std::string s = "configuration,n_cases,n_seeds";
  for (const std::string& k : plan.columns) {
    if (k != kSeedKey) s += "," + csv_cell(k);
  }
  for (const std::string& f : figures)
    s += "," + f + "_mean," + f + "_sd," + f + "_ci95_low," + f + "_ci95_high";
  s += "\n";
  for (const SweepConfiguration& g : plan.configurations) {
    std::size_t completed = 0;
    for (std::size_t i : g.cases) completed += cases[i].completed ? 1 : 0;
    s += csv_cell(g.name) + "," + std::to_string(g.cases.size()) + "," + std::to_string(completed);
    // The configuration's keys have the same values in each of its cases, the seed aside.
    const SweepCase& first = plan.cases[g.cases.front()];
    for (std::size_t k = 0; k < plan.columns.size(); ++k) {
      if (plan.columns[k] != kSeedKey) s += "," + csv_cell(first.column_values[k]);
    }
    for (std::size_t f = 0; f < figures.size(); ++f) {
      std::vector<double> values;
      for (std::size_t i : g.cases) {
        if (cases[i].completed && cases[i].values[f]) values.push_back(*cases[i].values[f]);
      }
      const analysis::RepeatStatistics st = analysis::repeat_statistics(values, 0.95);
      s += "," + number(st.mean) + "," + number(st.sd) + "," + number(st.ci_low) + "," + number(st.ci_high);
    }
    s += "\n";
  }
  return s;
}

}  // namespace talus::io
