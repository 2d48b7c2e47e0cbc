#pragma once
// history.csv: the header of every column of INTERFACE.md, one row per output interval.
#include <filesystem>

#include "analysis/history_row.hpp"
#include "io/files.hpp"

namespace talus::io {

class HistoryWriter {
 public:
  explicit HistoryWriter(const std::filesystem::path& path);
  void write(const analysis::HistoryRow& row);
  void commit() { file_.commit(); }

 private:
  AtomicStream file_;
};

}  // namespace talus::io
