// crush_box end to end (60 particles, to 6 % strain): it breaks particles, and breaks.csv, history.csv,
// particles_final.csv and summary.json tell the same story.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>
#include "scratch.hpp"

namespace fs = std::filesystem;

namespace {

std::vector<std::vector<std::string>> read_csv(const fs::path& p) {
  std::ifstream in(p);
  std::vector<std::vector<std::string>> rows;
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) cells.push_back(cell);
    if (!line.empty() && line.back() == ',') cells.push_back("");
    rows.push_back(cells);
  }
  return rows;
}

std::size_t column(const std::vector<std::string>& header, const std::string& name) {
  for (std::size_t k = 0; k < header.size(); ++k) {
    if (header[k] == name) return k;
  }
  ADD_FAILURE() << "no column " << name;
  return 0;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

TEST(CliCrush, ResultFilesAgree) {
  const fs::path out = talus_test::scratch_path("talus_cli_crush");
  fs::remove_all(out);
  const std::string cmd =
      std::string(TALUS_BIN) + " run " + TALUS_EXAMPLES +
      "/crush_box.toml --quiet --set sample.n_particles=60 --set test.axial_strain_max=0.06 --out " +
      out.string() + " > " + (out.string() + ".log") + " 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << slurp(out.string() + ".log");
  const auto breaks = read_csv(out / "breaks.csv");
  const auto history = read_csv(out / "history.csv");
  const auto particles = read_csv(out / "particles_final.csv");
  ASSERT_GE(breaks.size(), 2U) << "nothing broke";
  const std::size_t n_events = breaks.size() - 1;
  // history: the last row's event count and particle count.
  const auto& h = history[0];
  const auto& last = history.back();
  EXPECT_EQ(std::stoul(last[column(h, "n_break_events")]), n_events);
  EXPECT_EQ(std::stoul(last[column(h, "n_particles")]), 60 + n_events);
  EXPECT_EQ(particles.size() - 1, 60 + n_events);
  // summary.json
  const std::string summary = slurp(out / "summary.json");
  EXPECT_NE(summary.find("\"n_break_events\": " + std::to_string(n_events)), std::string::npos) << summary;
  // Genealogy: every fragment in particles_final.csv was born in a logged event from its parent_id, and
  // no broken parent is left.
  const auto& b = breaks[0];
  std::map<std::string, std::string> parent_of;
  std::set<std::string> broken;
  for (std::size_t r = 1; r < breaks.size(); ++r) {
    parent_of[breaks[r][column(b, "child_a_id")]] = breaks[r][column(b, "parent_id")];
    parent_of[breaks[r][column(b, "child_b_id")]] = breaks[r][column(b, "parent_id")];
    broken.insert(breaks[r][column(b, "parent_id")]);
  }
  const auto& ph = particles[0];
  std::set<std::string> broken_originals;
  for (std::size_t r = 1; r < particles.size(); ++r) {
    const std::string id = particles[r][column(ph, "id")];
    EXPECT_FALSE(broken.count(id)) << "broken parent " << id << " still present";
    if (particles[r][column(ph, "generation")] != "0") {
      ASSERT_TRUE(parent_of.count(id)) << "fragment " << id << " has no breakage event";
      EXPECT_EQ(parent_of[id], particles[r][column(ph, "parent_id")]);
    }
  }
  // breakage_percent = originals broken / 60.
  for (const auto& [child, parent] : parent_of) {
    std::string p = parent;
    while (parent_of.count(p)) p = parent_of[p];
    broken_originals.insert(p);
  }
  EXPECT_NEAR(std::stod(last[column(h, "breakage_percent")]),
              100.0 * static_cast<double>(broken_originals.size()) / 60.0, 1e-9);
  fs::remove_all(out);
  fs::remove(out.string() + ".log");
}
