#pragma once
// DIR/sweep_aggregate.csv: one row per configuration of a sweep (the cases that differ only in
// `sample.seed`), with the mean, sample standard deviation and 95 % confidence interval of the mean
// (Student's t, n - 1 degrees of freedom) of every summary figure over the configuration's completed
// cases (docs/sweeps.md).
#include <optional>
#include <string>
#include <vector>

#include "io/sweep_config.hpp"

namespace talus::io {

// What one case gave: whether it completed, and each figure of its summary (nullopt where it has none).
struct CaseFigures {
  bool completed = false;
  std::vector<std::optional<double>> values;  // one per figure name, in the order of `figures`
};

// The table; `cases` has one entry per case of the plan. A figure's statistics are over the completed
// cases that report it; cells without a value (no case, or one case for the spread) are empty.
std::string sweep_aggregate_csv(const SweepPlan& plan, const std::vector<std::string>& figures,
                                const std::vector<CaseFigures>& cases);

// A CSV cell: quoted when it holds a comma, a quote or a line break.
std::string csv_cell(const std::string& s);

}  // namespace talus::io
