// The stored side of the golden regression cases (golden_state.hpp).
#include "golden_state.hpp"

#include <gtest/gtest.h>

#include <gtest/gtest.h>
#include <algorithm>
#include <array>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

namespace talus_golden {

double total(const GoldenState& g, const std::string& name) {
  for (const Total& t : g.totals) {
    if (t.name == name) return t.value;
  }
  return std::numeric_limits<double>::quiet_NaN();
}

std::string format17(double x) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

std::string to_csv(const std::string& name, const GoldenState& g) {
  std::ostringstream out;
  out << "# Talus golden regression data, case " << name
      << ": the state after the last step (tests/golden/test_golden.cpp).\n"
      << "# Provenance (command, date, commit) in " << name
      << ".txt; regenerate as docs/validation.md says. SI units.\n"
      << kParticleHeader << "\n";
  for (const ParticleRow& r : g.particles) {
    out << r.id;
    for (double x : r.v) out << ',' << format17(x);
    out << '\n';
  }
  out << "# totals\nquantity,value\n";
  for (const Total& t : g.totals) {
    out << t.name << ',' << (t.exact ? std::to_string(static_cast<std::int64_t>(t.value)) : format17(t.value))
        << '\n';
  }
  return out.str();
}

// Parses what to_csv wrote; false (with a reason) on anything else.
bool parse_csv(const std::string& text, GoldenState& g, std::string& error) {
  std::istringstream in(text);
  std::string line;
  bool totals = false;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty()) continue;
    if (line[0] == '#') {
      if (line == "# totals") totals = true;
      continue;
    }
    if (line == kParticleHeader || line == "quantity,value") continue;
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) cells.push_back(cell);
    auto number = [&](const std::string& s, double& x) {
      char* end = nullptr;
      errno = 0;
      x = std::strtod(s.c_str(), &end);
      return errno == 0 && end != s.c_str() && *end == '\0';
    };
    if (!totals) {
      ParticleRow r;
      double id = 0;
      bool ok = cells.size() == 7 && number(cells[0], id);
      for (std::size_t k = 0; ok && k < 6; ++k) ok = number(cells[k + 1], r.v[k]);
      if (!ok) {
        error = "line " + std::to_string(line_no) + " is not a particle row: " + line;
        return false;
      }
      r.id = static_cast<std::int64_t>(id);
      g.particles.push_back(r);
    } else {
      Total t;
      if (cells.size() != 2 || !number(cells[1], t.value)) {
        error = "line " + std::to_string(line_no) + " is not a total: " + line;
        return false;
      }
      t.name = cells[0];
      g.totals.push_back(t);
    }
  }
  if (g.particles.empty() || g.totals.empty()) {
    error = "no particle rows or no totals";
    return false;
  }
  return true;
}

Scales scales_of(const GoldenState& g) {
  Scales sc{total(g, "mean_size_m"), 0.0};
  for (const ParticleRow& r : g.particles) sc.speed = std::max(sc.speed, std::hypot(r.v[3], r.v[4]));
  return sc;
}
// Tolerances of x, y, angle, vx, vy, omega. omega is compared as the speed it gives a point half a mean
// size from the centroid.
std::array<double, 6> tolerances(const Scales& sc) {
  const double pos = kPositionTol * sc.size;
  const double vel = kVelocityTol * sc.speed;
  return {pos, pos, kAngleTol, vel, vel, vel / (0.5 * sc.size)};
}

// Every difference beyond the tolerances, one line each (at most three per field).
std::vector<std::string> compare(const GoldenState& stored, const GoldenState& now) {
  std::vector<std::string> out;
  const std::array<double, 6> tol = tolerances(scales_of(stored));
  if (stored.particles.size() != now.particles.size()) {
    out.push_back("particle count: stored " + std::to_string(stored.particles.size()) + ", now " +
                  std::to_string(now.particles.size()));
  }
  int reported[6] = {};
  const std::size_t n = std::min(stored.particles.size(), now.particles.size());
  for (std::size_t i = 0; i < n; ++i) {
    const ParticleRow& a = stored.particles[i];
    const ParticleRow& b = now.particles[i];
    if (a.id != b.id) {
      out.push_back("row " + std::to_string(i) + ": stored id " + std::to_string(a.id) + ", now id " +
                    std::to_string(b.id));
      break;
    }
    for (std::size_t k = 0; k < 6; ++k) {
      const double d = std::abs(a.v[k] - b.v[k]);
      if (!(d <= tol[k]) && reported[k]++ < 3) {
        out.push_back("particle " + std::to_string(a.id) + " " + kFieldNames[k] + ": stored " +
                      format17(a.v[k]) + ", now " + format17(b.v[k]) + " (difference " + format17(d) +
                      ", tolerance " + format17(tol[k]) + ")");
      }
    }
  }
  for (const Total& t : now.totals) {
    const double s = total(stored, t.name);
    if (std::isnan(s)) {
      out.push_back("total " + t.name + " is not in the stored data");
      continue;
    }
    const bool ok = t.exact ? s == t.value : std::abs(s - t.value) <= kTotalTol * std::abs(s);
    if (!ok) {
      out.push_back(
          "total " + t.name + ": stored " + format17(s) + ", now " + format17(t.value) +
          (t.exact ? " (counts must be equal)" : " (relative tolerance " + format17(kTotalTol) + ")"));
    }
  }
  return out;
}

Drift drift_between(const GoldenState& ref, const GoldenState& other) {
  Drift d;
  const Scales sc = scales_of(ref);
  d.counts_equal = ref.particles.size() == other.particles.size();
  for (std::size_t i = 0; d.counts_equal && i < ref.particles.size(); ++i) {
    const auto& x = ref.particles[i].v;
    const auto& y = other.particles[i].v;
    d.position = std::max({d.position, std::abs(x[0] - y[0]) / sc.size, std::abs(x[1] - y[1]) / sc.size});
    d.angle = std::max(d.angle, std::abs(x[2] - y[2]));
    d.velocity = std::max({d.velocity, std::abs(x[3] - y[3]) / sc.speed, std::abs(x[4] - y[4]) / sc.speed});
    d.omega = std::max(d.omega, std::abs(x[5] - y[5]) * 0.5 * sc.size / sc.speed);
  }
  for (std::size_t k = 0; k < ref.totals.size(); ++k) {
    const double a = ref.totals[k].value;
    const double b = other.totals[k].value;
    if (ref.totals[k].exact) {
      d.counts_equal = d.counts_equal && a == b;
    } else if (a != 0.0) {
      d.totals = std::max(d.totals, std::abs(a - b) / std::abs(a));
    }
  }
  return d;
}

// ---------------------------------------------------------------------------------------------------
// Files

std::filesystem::path data_path(const std::string& name, const char* ext) {
  return std::filesystem::path(TALUS_GOLDEN_DIR) / (name + ext);
}

std::string regenerate_command(const std::string& name) {
  return "TALUS_UPDATE_GOLDEN=1 build/bin/test_golden --gtest_filter='golden/GoldenCase.MatchesStoredData/" +
         name + "'";
}

bool update_requested() {
  const char* env = std::getenv("TALUS_UPDATE_GOLDEN");
  return env && std::strcmp(env, "") != 0 && std::strcmp(env, "0") != 0;
}

// The output of a shell command, without its final newline ("" when it cannot run).
static std::string shell_line(const std::string& cmd) {
  std::string out;
  if (FILE* f = popen(cmd.c_str(), "r")) {
    char buf[256];
    while (std::fgets(buf, sizeof buf, f)) out += buf;
    pclose(f);
  }
  while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
  return out;
}

std::string provenance(const std::string& name, double seconds) {
  const std::time_t now = std::time(nullptr);
  char date[32];
  std::strftime(date, sizeof date, "%Y-%m-%d %H:%M UTC", std::gmtime(&now));
  const std::string src = TALUS_SOURCE_DIR;
  std::string commit = shell_line("git -C '" + src + "' rev-parse HEAD 2>/dev/null");
  if (commit.empty()) commit = "unknown (no git)";
  const std::string dirty =
      shell_line("git -C '" + src + "' status --porcelain --untracked-files=no 2>/dev/null");
  if (!dirty.empty()) commit += " plus uncommitted changes";
  std::ostringstream out;
  out << "case: " << name << "\n"
      << "command: " << regenerate_command(name) << "\n"
      << "date: " << date << "\n"
      << "commit: " << commit << "\n"
#if defined(__GNUC__) && !defined(__clang__)
      << "compiler: GCC " << __VERSION__ << "\n"
#endif
#ifdef NDEBUG
      << "build: optimised (NDEBUG)\n"
#else
      << "build: debug (assertions on)\n"
#endif
#if defined(__GNUC__) && defined(__x86_64__)
      << "cpu: AVX2 " << (__builtin_cpu_supports("avx2") ? "yes" : "no") << ", FMA "
      << (__builtin_cpu_supports("fma") ? "yes" : "no") << "\n"
#endif
      << "run time: " << format17(std::round(seconds * 1000.0) / 1000.0) << " s\n";
  return out.str();
}

bool read_file(const std::filesystem::path& path, std::string& text) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  std::ostringstream ss;
  ss << in.rdbuf();
  text = ss.str();
  return true;
}

void write_file(const std::filesystem::path& path, const std::string& text) {
  std::filesystem::create_directories(path.parent_path());
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
  ASSERT_TRUE(out.good()) << "could not write " << path;
}

}  // namespace talus_golden
