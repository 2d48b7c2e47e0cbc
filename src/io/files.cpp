#include "io/files.hpp"

#include <fmt/format.h>

#include <cmath>
#include <system_error>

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

void AtomicStream::commit() {
  out_.flush();
  if (!out_) throw RunError("write failed: " + tmp_.string());
  out_.close();
  std::error_code ec;
  fs::rename(tmp_, path_, ec);
  if (ec) throw RunError("cannot rename " + tmp_.string() + ": " + ec.message());
}

void prepare_output_dir(const fs::path& dir, bool force) {
  std::error_code ec;
  if (fs::exists(dir, ec)) {
    if (!fs::is_directory(dir, ec)) {
      throw InputError({dir.string(), 0, {}}, "output path exists and is not a folder", "a folder");
    }
    if (!fs::is_empty(dir, ec)) {
      if (!force) {
        throw InputError({dir.string(), 0, {}}, "output folder already holds results",
                         "a new or empty folder, or --force to overwrite");
      }
      for (const auto& entry : fs::directory_iterator(dir)) fs::remove_all(entry.path());
    }
  }
  fs::create_directories(dir, ec);
  if (ec) throw RunError("cannot create output folder " + dir.string() + ": " + ec.message());
}

std::string format_double(double v) {
  if (!std::isfinite(v)) return std::isnan(v) ? "nan" : (v > 0 ? "inf" : "-inf");
  return fmt::format("{}", v);
}

}  // namespace talus::io
