#include "io/files.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <system_error>
#include <vector>

#include "core/error.hpp"

namespace talus::io {
namespace fs = std::filesystem;

void write_file_atomic(const fs::path& path, const std::string& content) {
  const fs::path tmp = path.parent_path() / ("." + path.filename().string() + ".tmp");
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw RunError("cannot write " + tmp.string());
    out << content;
    out.flush();
    if (!out) throw RunError("write failed: " + tmp.string());
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) throw RunError("cannot rename " + tmp.string() + " to " + path.string() + ": " + ec.message());
}

AtomicStream::AtomicStream(fs::path path)
    : path_(std::move(path)), tmp_(path_.parent_path() / ("." + path_.filename().string() + ".tmp")) {
  out_.open(tmp_, std::ios::binary | std::ios::trunc);
  if (!out_) throw RunError("cannot write " + tmp_.string());
}

AtomicStream::AtomicStream(fs::path path, std::uint64_t resume_at)
    : path_(std::move(path)), tmp_(path_.parent_path() / ("." + path_.filename().string() + ".tmp")) {
  std::error_code ec;
  // An interrupted run commits what it had written; its continuation takes the file back.
  if (!fs::exists(tmp_) && fs::exists(path_)) fs::rename(path_, tmp_, ec);
  const auto size = fs::file_size(tmp_, ec);
  if (ec || size < resume_at)
    throw RunError("cannot resume " + tmp_.string() + ": missing or shorter than the checkpoint says");
  fs::resize_file(tmp_, resume_at, ec);
  if (ec) throw RunError("cannot resume " + tmp_.string() + ": " + ec.message());
  out_.open(tmp_, std::ios::binary | std::ios::app);
  if (!out_) throw RunError("cannot write " + tmp_.string());
}

std::uint64_t AtomicStream::offset() {
  out_.flush();
  if (!out_) throw RunError("write failed: " + tmp_.string());
  return static_cast<std::uint64_t>(out_.tellp());
}

void AtomicStream::commit() {
  out_.flush();
  if (!out_) throw RunError("write failed: " + tmp_.string());
  out_.close();
  std::error_code ec;
  fs::rename(tmp_, path_, ec);
  if (ec) throw RunError("cannot rename " + tmp_.string() + ": " + ec.message());
}

bool is_result_entry(const std::string& name) {
  // Every name written into an output folder by talus run, resume, fea, calibrate, sweep, plot and report
  // (INTERFACE.md), and their atomic writers' hidden temporaries ".NAME.tmp".
  static const std::set<std::string> kNames = {"config.resolved.toml",
                                               "summary.json",
                                               "history.csv",
                                               "breaks.csv",
                                               "particles_final.csv",
                                               "psd_initial.csv",
                                               "psd_final.csv",
                                               "vtk",
                                               "checkpoint",
                                               "figures",
                                               "report.html",
                                               "result.json",
                                               "elements.csv",
                                               "mesh.vtu",
                                               "calibration.csv",
                                               "sweep.csv",
                                               "sweep_aggregate.csv",
                                               "sweep.resolved.toml",
                                               "logs",
                                               ".sweep"};
  if (kNames.count(name)) return true;
  const std::string tmp = ".tmp";
  return name.size() > 1 + tmp.size() && name.front() == '.' && name.ends_with(tmp) &&
         kNames.count(name.substr(1, name.size() - 1 - tmp.size()));
}

void prepare_output_dir(const fs::path& dir, bool force) {
  std::error_code ec;
  if (fs::exists(dir, ec)) {
    if (!fs::is_directory(dir, ec)) {
      throw InputError({dir.string(), 0, {}}, "output path exists and is not a folder", "a folder");
    }
    std::vector<fs::path> results;
    for (const auto& entry : fs::directory_iterator(dir)) {
      if (is_result_entry(entry.path().filename().string())) results.push_back(entry.path());
    }
    std::sort(results.begin(), results.end());
    if (!results.empty() && !force) {
      throw InputError({dir.string(), 0, {}},
                       "output folder already holds results (" + results.front().filename().string() +
                           (results.size() > 1 ? ", ..." : "") + ")",
                       "a new folder, one without results, or --force to overwrite them");
    }
    for (const fs::path& p : results) fs::remove_all(p);
  }
  fs::create_directories(dir, ec);
  if (ec) throw RunError("cannot create output folder " + dir.string() + ": " + ec.message());
}

std::string format_double(double v) {
  if (!std::isfinite(v)) return std::isnan(v) ? "nan" : (v > 0 ? "inf" : "-inf");
  return fmt::format("{}", v);
}

}  // namespace talus::io
