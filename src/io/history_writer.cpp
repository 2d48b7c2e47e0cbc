#include "io/history_writer.hpp"

namespace talus::io {

using analysis::Col;

HistoryWriter::HistoryWriter(const std::filesystem::path& path) : file_(path) {
  auto& out = file_.stream();
  for (int c = 0; c < static_cast<int>(Col::kCount); ++c) {
    out << (c ? "," : "") << analysis::kColumnNames[static_cast<std::size_t>(c)];
    if (c == static_cast<int>(Col::kTime)) out << ",stage";
  }
  out << '\n';
}

HistoryWriter::HistoryWriter(const std::filesystem::path& path, std::uint64_t resume_at)
    : file_(path, resume_at) {}

void HistoryWriter::write(const analysis::HistoryRow& row) {
  auto& out = file_.stream();
  for (int c = 0; c < static_cast<int>(Col::kCount); ++c) {
    if (c) out << ',';
    const auto& v = row.v[static_cast<std::size_t>(c)];
    if (v) out << format_double(*v);
    if (c == static_cast<int>(Col::kTime)) out << ',' << row.stage;
  }
  out << '\n';
}

}  // namespace talus::io
