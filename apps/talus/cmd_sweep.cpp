// `talus sweep SWEEP.toml`: a parameter study. Every case of the sweep file runs as its own `talus run`
// into DIR/CASE_NAME/, side by side on the local cores (--jobs) or spread over MPI ranks (rank r takes
// cases r, r + size, ... of those that do not repeat an earlier case's configuration); rank 0 then gathers
// every case's figures into DIR/sweep.csv, in the order the cases are defined, so the results do not depend
// on how the cases were spread, and the statistics over the seeds of each configuration into
// DIR/sweep_aggregate.csv. Run again into the same DIR, a sweep skips the cases that completed and
// reruns the others.
#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string_view>
#include <thread>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "case_processes.hpp"
#include "cli_checks.hpp"
#include "commands.hpp"
#include "core/error.hpp"
#include "io/files.hpp"
#include "io/sweep_aggregate.hpp"
#include "io/sweep_config.hpp"
#include "sweep_cases.hpp"

namespace {

namespace fs = std::filesystem;
using talus::InputError;
using talus::app::read_json_file;
using talus::io::SweepCase;
using talus::io::SweepPlan;
using Statuses = talus::app::SweepStatuses;

struct SweepOptions {
  std::string file;
  std::string out;
  int jobs = 1;
  int threads = 1;
  std::string part;  // "I/N": only cases I, I + N, ... (a batch job array's task)
  bool force = false;
  bool quiet = false;
};

// The summary.json figures of every case that sweep.csv carries (INTERFACE.md).
const char* const kFigures[] = {"phi_max_deg",     "q_max_pa",       "breakage_percent_final",
                                "marsal_bg_final", "n_break_events", "wall_time_s"};

// MPI ranks as OpenMPI's mpirun announces them to every process it starts. The ranks need only their
// number and a way to tell rank 0 that they are done, which a file in the shared output folder gives, so
// the program does not link libmpi (docs/dependencies.md).
// A `--part I/N` is a rank that runs its cases and leaves the table to a later sweep.
struct Ranks {
  int rank = 0;
  int size = 1;
  std::string job;     // the same for every rank of one mpirun, another for the next
  bool gather = true;  // rank 0 writes sweep.csv once every rank is done (false for a --part)
};

Ranks detect_ranks() {
  Ranks r;
  const char* rank = std::getenv("OMPI_COMM_WORLD_RANK");
  const char* size = std::getenv("OMPI_COMM_WORLD_SIZE");
  if (!rank || !size) return r;
  r.rank = std::atoi(rank);
  r.size = std::atoi(size);
  if (r.size < 1 || r.rank < 0 || r.rank >= r.size)
    throw InputError({"OMPI_COMM_WORLD_RANK", 0, {}}, "rank " + std::string(rank) + " of " + size,
                     "a rank between 0 and the size - 1");
  for (const char* name : {"OMPI_MCA_ess_base_jobid", "PMIX_NAMESPACE"}) {
    if (const char* j = std::getenv(name)) {
      r.job = j;
      break;
    }
  }
  return r;
}

Ranks parse_part(const std::string& part) {
  Ranks r;
  r.gather = false;
  const auto slash = part.find('/');
  try {
    r.rank = std::stoi(part.substr(0, slash));
    r.size = slash == std::string::npos ? 0 : std::stoi(part.substr(slash + 1));
  } catch (const std::exception&) {
    r.size = 0;
  }
  if (r.size < 1 || r.rank < 0 || r.rank >= r.size || std::getenv("OMPI_COMM_WORLD_SIZE"))
    throw InputError({"--part", 0, {}}, "'" + part + "' is not a part of the sweep, or runs under mpirun",
                     "I/N with 0 <= I < N, without mpirun");
  return r;
}

std::string prefix(const Ranks& r) {
  if (r.size == 1) return "talus sweep: ";
  return fmt::format("talus sweep ({} {}): ", r.gather ? "rank" : "part", r.rank);
}

bool all_completed(const Statuses& status) {
  return std::all_of(status.begin(), status.end(), [](const auto& s) { return s.second == "completed"; });
}

fs::path rank_file(const fs::path& out, int rank) {
  return out / ".sweep" / ("rank-" + std::to_string(rank) + ".json");
}

// A rank other than 0 tells rank 0 it is done, and how its cases ended.
void post_statuses(const fs::path& out, const Ranks& r, const Statuses& status) {
  nlohmann::ordered_json j;
  j["job"] = r.job;
  j["size"] = r.size;
  for (const auto& [i, s] : status) j["status"][std::to_string(i)] = s;
  fs::create_directories(out / ".sweep");
  talus::io::write_file_atomic(rank_file(out, r.rank), j.dump(1) + "\n");
}

// Rank 0 waits for every other rank of this mpirun to post its statuses (files of earlier runs carry
// another job id). Stopped meanwhile, it leaves the missing ones unknown.
void gather_statuses(const fs::path& out, const Ranks& r, Statuses& status) {
  for (int k = 1; k < r.size; ++k) {
    for (;;) {
      const nlohmann::json j = read_json_file(rank_file(out, k));
      if (j.is_object() && j.value("job", std::string{}) == r.job && j.value("size", 0) == r.size) {
        for (const auto& [i, s] : j["status"].items()) status[std::stoul(i)] = s.get<std::string>();
        std::error_code ec;
        fs::remove(rank_file(out, k), ec);
        break;
      }
      if (talus::app::stop_requested()) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
    }
  }
}

std::string figure_text(const nlohmann::json& v) {
  if (v.is_number_integer()) return std::to_string(v.get<std::int64_t>());
  if (v.is_number()) return talus::io::format_double(v.get<double>());
  if (v.is_string()) return v.get<std::string>();
  if (v.is_boolean()) return v.get<bool>() ? "true" : "false";
  return "";
}

std::string status_of(const Statuses& status, std::size_t i) {
  const auto it = status.find(i);
  return it == status.end() ? "unknown" : it->second;
}

// Each case's summary.json, null for a case that did not complete.
std::vector<nlohmann::json> read_summaries(const SweepPlan& plan, const fs::path& out,
                                           const Statuses& status) {
  std::vector<nlohmann::json> s;
  for (std::size_t i = 0; i < plan.cases.size(); ++i)
    s.push_back(status_of(status, i) == "completed"
                    ? read_json_file(out / plan.cases[i].name / "summary.json")
                    : nlohmann::json{});
  return s;
}

std::string sweep_csv(const SweepPlan& plan, const Statuses& status,
                      const std::vector<nlohmann::json>& summaries) {
  using talus::io::csv_cell;
  std::string s = "case,status";
  for (const std::string& k : plan.columns) s += "," + csv_cell(k);
  for (const char* f : kFigures) s += std::string(",") + f;
  s += "\n";
  for (std::size_t i = 0; i < plan.cases.size(); ++i) {
    const SweepCase& c = plan.cases[i];
    s += csv_cell(c.name) + "," + status_of(status, i);
    for (const std::string& v : c.column_values) s += "," + csv_cell(v);
    const nlohmann::json& summary = summaries[i];
    for (const char* f : kFigures)
      s += "," +
           (summary.is_object() && summary.contains(f) ? csv_cell(figure_text(summary[f])) : std::string{});
    s += "\n";
  }
  return s;
}

// The seed statistics of every figure of sweep.csv but the wall time, which varies between identical
// runs: without it sweep_aggregate.csv is the same file whenever the same sweep is run.
std::string aggregate_csv(const SweepPlan& plan, const Statuses& status,
                          const std::vector<nlohmann::json>& summaries) {
  std::vector<std::string> figures;
  for (const char* f : kFigures) {
    if (std::string_view(f) != "wall_time_s") figures.emplace_back(f);
  }
  std::vector<talus::io::CaseFigures> cases;
  for (std::size_t i = 0; i < plan.cases.size(); ++i) {
    talus::io::CaseFigures c;
    c.completed = status_of(status, i) == "completed" && summaries[i].is_object();
    for (const std::string& f : figures) {
      const bool has = c.completed && summaries[i].contains(f) && summaries[i][f].is_number();
      c.values.push_back(has ? std::optional<double>(summaries[i][f].get<double>()) : std::nullopt);
    }
    cases.push_back(std::move(c));
  }
  return talus::io::sweep_aggregate_csv(plan, figures, cases);
}

void check_out_dir(const fs::path& out) {
  std::error_code ec;
  if (fs::exists(out, ec) && !fs::is_directory(out, ec))
    throw InputError({out.string(), 0, {}}, "output path exists and is not a folder", "a folder");
  for (const char* f : {"summary.json", "history.csv", "result.json"}) {
    if (fs::exists(out / f, ec))
      throw InputError({out.string(), 0, {}}, "holds the results of a single run, not of a sweep",
                       "a new folder, or the folder of this sweep");
  }
}

// Rank 0: everything into sweep.csv and the seed statistics into sweep_aggregate.csv, and a line on how
// the sweep went.
int write_table(const SweepPlan& plan, const fs::path& out, Statuses& status, const Ranks& r,
                const talus::app::SweepSettings& s, double seconds) {
  const std::vector<nlohmann::json> summaries = read_summaries(plan, out, status);
  talus::io::write_file_atomic(out / "sweep.csv", sweep_csv(plan, status, summaries));
  talus::io::write_file_atomic(out / "sweep_aggregate.csv", aggregate_csv(plan, status, summaries));
  std::error_code ec;
  if (fs::is_empty(out / "logs", ec) && !ec) fs::remove(out / "logs", ec);
  const bool ok = all_completed(status) && status.size() == plan.cases.size();
  const auto completed =
      std::count_if(status.begin(), status.end(), [](const auto& st) { return st.second == "completed"; });
  if (!s.quiet || !ok)
    fmt::print(stderr, "{}{} of {} cases completed in {:.1f} s; table in {}\n", prefix(r), completed,
               plan.cases.size(), seconds, (out / "sweep.csv").string());
  return ok ? 0 : 1;
}

int sweep(const SweepOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  // 1. Every case validated before anything runs or any folder is written.
  const SweepPlan plan = talus::io::load_sweep(o.file);
  const Ranks r = o.part.empty() ? detect_ranks() : parse_part(o.part);
  talus::app::SweepSettings s;
  s.out = o.out.empty() ? fs::path("out") / fs::path(o.file).stem() : fs::path(o.out);
  s.jobs = o.jobs;
  s.threads = o.threads;
  s.force = o.force;
  s.quiet = o.quiet;
  s.prefix = prefix(r);
  check_out_dir(s.out);
  talus::app::check_case_folders(plan, s);
  fs::create_directories(s.out);
  if (r.rank == 0)
    talus::io::write_file_atomic(s.out / "sweep.resolved.toml", talus::io::sweep_resolved_toml(plan));
  // 2. This rank's cases: of the cases that do not repeat an earlier one's configuration, r, r + size, ...
  //    Each repeat then gets the results of its original from the rank that ran it.
  talus::app::install_stop_handlers();
  std::vector<std::size_t> mine;
  std::size_t originals = 0;
  for (std::size_t i = 0; i < plan.cases.size(); ++i) {
    if (plan.cases[i].same_as >= 0) continue;
    if (originals++ % static_cast<std::size_t>(r.size) == static_cast<std::size_t>(r.rank)) mine.push_back(i);
  }
  if (r.rank == 0 && !s.quiet && originals < plan.cases.size())
    fmt::print(stderr,
               "{}{} of {} cases repeat the configuration of an earlier case: run once, results copied\n",
               s.prefix, plan.cases.size() - originals, plan.cases.size());
  Statuses status = talus::app::run_cases(plan, mine, s);
  status.merge(talus::app::copy_repeats(plan, status, s));
  if (!r.gather) return all_completed(status) ? 0 : 1;
  // Only rank 0 reports the sweep's outcome: a rank that exits non-zero makes mpirun kill the others.
  if (r.rank != 0) {
    post_statuses(s.out, r, status);
    return 0;
  }
  // 3. The table.
  gather_statuses(s.out, r, status);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return write_table(plan, s.out, status, r, s, seconds);
}

}  // namespace

void register_sweep_command(CLI::App& app) {
  auto opts = std::make_shared<SweepOptions>();
  CLI::App* cmd =
      app.add_subcommand("sweep", "Run a parameter study: every case of a sweep file (docs/sweeps.md)");
  cmd->add_option("sweep", opts->file, "Sweep file (TOML)")->required();
  cmd->add_option("--out", opts->out, "Output folder (default out/<sweep file stem>)");
  cmd->add_option("--jobs", opts->jobs, "Cases run side by side, per MPI rank (default 1)")
      ->check(talus::app::integer_at_least(1));
  cmd->add_option("--threads", opts->threads, "OpenMP threads of each case (default 1)")
      ->check(talus::app::integer_at_least(1));
  cmd->add_option("--part", opts->part, "Run only part I of N: cases I, I + N, ... (no sweep.csv)");
  cmd->add_flag("--force", opts->force, "Rerun every case, also those already completed");
  cmd->add_flag("--quiet", opts->quiet, "No progress output (failures are still reported)");
  cmd->callback([opts]() {
    const int rc = sweep(*opts);
    if (rc != 0) throw CLI::RuntimeError(rc);
  });
}
