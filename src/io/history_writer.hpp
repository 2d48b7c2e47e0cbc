#pragma once
// history.csv: the header of every column of INTERFACE.md, one row per output interval.
#include <filesystem>

#include "analysis/history_row.hpp"
#include "io/files.hpp"

namespace talus::io {

class HistoryWriter {
 public:
  explicit HistoryWriter(const std::filesystem::path& path);
  // Continues an interrupted history at `resume_at` bytes (see AtomicStream); writes no header.
  HistoryWriter(const std::filesystem::path& path, std::uint64_t resume_at);
  void write(const analysis::HistoryRow& row);
  std::uint64_t offset() { return file_.offset(); }
  void commit() { file_.commit(); }

 private:
  AtomicStream file_;
};

}  // namespace talus::io
