#include "sweep_cases.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <deque>
#include <fstream>
#include <optional>
#include <set>
#include <sstream>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "case_processes.hpp"
#include "core/error.hpp"
#include "io/files.hpp"

namespace talus::app {
namespace {

namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string summary_status(const fs::path& case_dir) {
  const nlohmann::json s = read_json_file(case_dir / "summary.json");
  return s.is_object() && s.contains("status") && s["status"].is_string() ? s["status"].get<std::string>()
                                                                          : "";
}

// A case's configuration without its thread count, which results do not depend on.
std::optional<toml::table> config_without_threads(const std::string& text) {
  try {
    toml::table t = toml::parse(std::string_view(text), std::string("config.resolved.toml"));
    if (toml::table* run = t["run"].as_table()) run->erase("threads");
    return t;
  } catch (const toml::parse_error&) {
    return std::nullopt;
  }
}

enum class Prior { kNone, kCompleted, kResumable, kUnfinished };

bool same_config(const fs::path& case_dir, const io::SweepCase& c) {
  const auto done = config_without_threads(slurp(case_dir / "config.resolved.toml"));
  return done && done == config_without_threads(c.resolved_toml);
}

// What a case's folder already holds. An interrupted run of the same configuration that left a
// checkpoint is resumed (`talus resume` continues the configuration of the folder); anything else that
// did not complete is run again from the start.
Prior prior_state(const fs::path& case_dir, const io::SweepCase& c, bool force) {
  std::error_code ec;
  if (!fs::is_directory(case_dir, ec) || fs::is_empty(case_dir, ec)) return Prior::kNone;
  if (force) return Prior::kUnfinished;
  const std::string status = summary_status(case_dir);
  if (status == "completed") {
    if (same_config(case_dir, c)) return Prior::kCompleted;
    throw InputError({case_dir.string(), 0, {}},
                     "holds the completed results of another configuration of case '" + c.name + "'",
                     "the same sweep file, --force to rerun every case, or another --out");
  }
  const bool checkpoint = fs::exists(case_dir / "checkpoint" / "state.bin", ec) ||
                          fs::exists(case_dir / "checkpoint" / "state.prev.bin", ec);
  const bool stopped = status.empty() || status == "interrupted";  // killed, or stopped by a signal
  return checkpoint && stopped && same_config(case_dir, c) ? Prior::kResumable : Prior::kUnfinished;
}

// The case's lock, or -1 if another process holds it (and `wait` is false, or the wait was interrupted).
int lock_case(const fs::path& out, const std::string& name, bool wait) {
  fs::create_directories(out / ".sweep");
  const fs::path p = out / ".sweep" / (name + ".lock");
  const int fd = open(p.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) throw RunError("cannot create " + p.string());
  if (flock(fd, LOCK_EX | (wait ? 0 : LOCK_NB)) == 0) return fd;
  close(fd);
  return -1;
}

// DIR/to becomes a copy of DIR/from (a completed case of the same configuration), built beside it and
// renamed into place, so that it is whole or absent. The copy's config.resolved.toml and summary.json name
// it.
void copy_case_folder(const fs::path& out, const io::SweepCase& from, const io::SweepCase& to) {
  const fs::path tmp = out / ".sweep" / ("copy-" + to.name), dest = out / to.name;
  fs::remove_all(tmp);
  fs::copy(out / from.name, tmp, fs::copy_options::recursive);
  fs::remove_all(tmp / "checkpoint");
  talus::io::write_file_atomic(tmp / "config.resolved.toml", to.resolved_toml);
  std::ifstream in(tmp / "summary.json");
  nlohmann::ordered_json summary = nlohmann::ordered_json::parse(in, nullptr, false);
  in.close();
  if (summary.is_object()) {
    summary["case"] = to.name;
    summary["same_configuration_as"] = from.name;
    talus::io::write_file_atomic(tmp / "summary.json", summary.dump(2) + "\n");
  }
  fs::remove_all(dest);
  fs::rename(tmp, dest);
}

std::string last_line(const std::string& text) {
  const std::size_t end = text.find_last_not_of('\n');
  if (end == std::string::npos) return "";
  const std::size_t start = text.rfind('\n', end);
  const std::size_t from = start == std::string::npos ? 0 : start + 1;
  return text.substr(from, end - from + 1);
}

class Scheduler {
 public:
  Scheduler(const io::SweepPlan& plan, const SweepSettings& s) : plan_(plan), s_(s), procs_(s.jobs) {}
  SweepStatuses run(const std::vector<std::size_t>& indices);

 private:
  enum class Start { kStarted, kDone, kBusy };
  Start start(std::size_t i, bool wait);
  void fill();
  void finish(const CaseExit& e);
  std::vector<std::string> run_args(const io::SweepCase& c, Prior prior) const;

  const io::SweepPlan& plan_;
  const SweepSettings& s_;
  CaseProcesses procs_;
  std::deque<std::size_t> todo_;
  std::deque<std::size_t> busy_;   // cases another process was running at the last look
  std::set<std::size_t> resumed_;  // cases being resumed from a checkpoint
  std::set<std::size_t> afresh_;   // cases whose resume failed: run again from the start
  SweepStatuses status_;
  int done_ = 0;
  int total_ = 0;
};

SweepStatuses Scheduler::run(const std::vector<std::size_t>& indices) {
  for (std::size_t i : indices) {
    if (prior_state(s_.out / plan_.cases[i].name, plan_.cases[i], s_.force) == Prior::kCompleted) {
      status_[i] = "completed";
    } else {
      todo_.push_back(i);
    }
  }
  // Cases with breakage first (they are the long ones), each group in case order: with a few cores the
  // short cases then fill the gaps at the end instead of a long case running alone.
  std::stable_partition(todo_.begin(), todo_.end(), [&](std::size_t i) { return plan_.cases[i].breakage; });
  total_ = static_cast<int>(todo_.size());
  if (!s_.quiet)
    fmt::print(stderr, "{}{} of {} cases to run ({} completed already), {} at a time, {} thread(s) each\n",
               s_.prefix, total_, indices.size(), status_.size(), s_.jobs, s_.threads);
  while (!stop_requested()) {
    fill();
    if (procs_.empty()) {
      // fill() had room, so only cases that other processes run are left: wait for one.
      if (busy_.empty()) break;
      const std::size_t i = busy_.front();
      busy_.pop_front();
      if (!s_.quiet)
        fmt::print(stderr, "{}waiting for {}, which another sweep is running\n", s_.prefix,
                   plan_.cases[i].name);
      if (start(i, true) == Start::kBusy) busy_.push_back(i);
      continue;
    }
    finish(procs_.wait_one());
  }
  while (!procs_.empty()) finish(procs_.wait_one());  // a stop: wait_one has sent them SIGTERM
  for (const auto* q : {&todo_, &busy_}) {
    for (std::size_t i : *q) status_[i] = "not run";
  }
  return status_;
}

// Starts cases while there is room: first those not looked at yet, then, once each, those that other
// processes were running.
void Scheduler::fill() {
  std::size_t retries = busy_.size();
  while (!procs_.full() && !stop_requested()) {
    std::size_t i = 0;
    if (!todo_.empty()) {
      i = todo_.front();
      todo_.pop_front();
    } else if (retries > 0) {
      --retries;
      i = busy_.front();
      busy_.pop_front();
    } else {
      return;
    }
    if (start(i, false) == Start::kBusy) busy_.push_back(i);
  }
}

// Under the case's lock the folder is looked at again: another process may have completed it meanwhile.
Scheduler::Start Scheduler::start(std::size_t i, bool wait) {
  const io::SweepCase& c = plan_.cases[i];
  const int fd = lock_case(s_.out, c.name, wait);
  if (fd < 0) return Start::kBusy;
  Prior now = prior_state(s_.out / c.name, c, s_.force);
  if (now == Prior::kResumable && afresh_.count(i)) now = Prior::kUnfinished;
  if (now == Prior::kCompleted) {
    close(fd);
    status_[i] = "completed";
    if (!s_.quiet)
      fmt::print(stderr, "{}[{}/{}] {} completed by another sweep\n", s_.prefix, ++done_, total_, c.name);
    return Start::kDone;
  }
  if (now == Prior::kResumable) {
    resumed_.insert(i);
    if (!s_.quiet) fmt::print(stderr, "{}resuming {} from its checkpoint\n", s_.prefix, c.name);
  }
  fs::create_directories(s_.out / "logs");
  procs_.start(i, run_args(c, now), s_.out / "logs" / (c.name + ".log"), fd);
  close(fd);  // the case process holds the lock now
  return Start::kStarted;
}

std::vector<std::string> Scheduler::run_args(const io::SweepCase& c, Prior prior) const {
  const std::string dir = (s_.out / c.name).string();
  const std::string threads = std::to_string(s_.threads);
  if (prior == Prior::kResumable) return {"talus", "resume", dir, "--threads", threads, "--quiet"};
  std::vector<std::string> a = {"talus", "run",    plan_.base.string(), "--out", dir, "--threads",
                                threads, "--quiet"};
  for (const std::string& o : c.run_overrides()) {
    a.push_back("--set");
    a.push_back(o);
  }
  if (prior == Prior::kUnfinished) a.push_back("--force");
  return a;
}

// The status of a case whose process ended, with a line on stderr. Its log (the case's stdout and
// stderr) is kept only if it says something.
void Scheduler::finish(const CaseExit& e) {
  const io::SweepCase& c = plan_.cases[e.index];
  const fs::path log = s_.out / "logs" / (c.name + ".log");
  const std::string said = last_line(slurp(log));
  std::error_code ec;
  if (said.empty()) fs::remove(log, ec);
  const std::string status = e.exit_code == 0                                   ? "completed"
                             : summary_status(s_.out / c.name) == "interrupted" ? "interrupted"
                                                                                : "failed";
  if (resumed_.erase(e.index) && status == "failed" && !stop_requested()) {
    fmt::print(stderr, "{}{}: resume failed{}; running it again from the start\n", s_.prefix, c.name,
               said.empty() ? std::string{} : " (" + said + ")");
    afresh_.insert(e.index);
    todo_.push_front(e.index);
    return;
  }
  status_[e.index] = status;
  ++done_;
  if (status == "completed") {
    if (!s_.quiet)
      fmt::print(stderr, "{}[{}/{}] {} completed in {:.1f} s\n", s_.prefix, done_, total_, c.name, e.seconds);
    return;
  }
  const std::string how =
      e.exit_code >= 0 ? fmt::format("exit status {}", e.exit_code) : fmt::format("signal {}", e.signal);
  fmt::print(stderr, "{}[{}/{}] {} {} ({}){}\n", s_.prefix, done_, total_, c.name, status, how,
             said.empty() ? std::string{} : ": " + said + "; log in " + log.string());
}

}  // namespace

nlohmann::json read_json_file(const fs::path& path) {
  std::ifstream in(path);
  if (!in) return {};
  nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  return j.is_discarded() ? nlohmann::json{} : j;
}

void check_case_folders(const io::SweepPlan& plan, const SweepSettings& s) {
  for (const io::SweepCase& c : plan.cases) prior_state(s.out / c.name, c, s.force);
}

SweepStatuses run_cases(const io::SweepPlan& plan, const std::vector<std::size_t>& indices,
                        const SweepSettings& s) {
  return Scheduler(plan, s).run(indices);
}

SweepStatuses copy_repeats(const io::SweepPlan& plan, const SweepStatuses& originals,
                           const SweepSettings& s) {
  SweepStatuses out;
  for (std::size_t i = 0; i < plan.cases.size(); ++i) {
    const io::SweepCase& c = plan.cases[i];
    const auto o = c.same_as < 0 ? originals.end() : originals.find(static_cast<std::size_t>(c.same_as));
    if (o == originals.end()) continue;
    if (o->second != "completed" || stop_requested()) {
      out[i] = o->second == "completed" ? "not run" : o->second;
      continue;
    }
    const int fd = lock_case(s.out, c.name, true);
    if (fd < 0) {
      out[i] = "not run";
      continue;
    }
    if (prior_state(s.out / c.name, c, s.force) != Prior::kCompleted) {
      copy_case_folder(s.out, plan.cases[o->first], c);
      if (!s.quiet)
        fmt::print(stderr, "{}{}: the same configuration as {}; its results copied\n", s.prefix, c.name,
                   plan.cases[o->first].name);
    }
    close(fd);
    out[i] = "completed";
  }
  return out;
}

}  // namespace talus::app
