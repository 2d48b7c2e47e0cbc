// The binary VTK XML encoding (io/vtk_xml.hpp): each appended array is VTK's zlib block layout (a UInt64
// header [blocks, block size, last block's size, compressed sizes] and independent zlib streams), which
// zlib's own inflate must turn back into the exact bytes, also across block boundaries; the XML part
// points at each array by its offset; a snapshot of a world holds the fields it declares.
#include <gtest/gtest.h>
#include <zlib.h>

#include <cstring>
#include <regex>
#include <vector>

#include "io/vtk_writer.hpp"
#include "io/vtk_xml.hpp"

using namespace talus;

namespace {

std::uint64_t word(const std::string& s, std::size_t at) {
  std::uint64_t v = 0;
  std::memcpy(&v, s.data() + at, sizeof v);
  return v;
}

// Inflates a block written by vtk_compressed_block with zlib's uncompress (independent of the writer).
std::string inflate(const std::string& block, std::size_t* used = nullptr) {
  const std::uint64_t n = word(block, 0);
  const std::uint64_t full = word(block, 8);
  const std::uint64_t last = word(block, 16);
  std::size_t at = 24 + 8 * n;
  std::string out;
  for (std::uint64_t k = 0; k < n; ++k) {
    const std::uint64_t size = word(block, 24 + 8 * k);
    const std::uint64_t expect = (k + 1 == n && last != 0) ? last : full;
    std::string buf(expect, '\0');
    uLongf got = expect;
    EXPECT_EQ(uncompress(reinterpret_cast<Bytef*>(buf.data()), &got,
                         reinterpret_cast<const Bytef*>(block.data() + at), size),
              Z_OK);
    EXPECT_EQ(got, expect);
    out += buf;
    at += size;
  }
  if (used) *used = at;
  return out;
}

}  // namespace

TEST(VtkXml, CompressedBlocksInflateToTheSameBytes) {
  // 10000 doubles = 80000 bytes: two full 32768-byte blocks and a partial one of 14464.
  std::vector<double> v(10000);
  for (std::size_t k = 0; k < v.size(); ++k) v[k] = std::sin(0.01 * static_cast<double>(k)) * 1e-3;
  const std::string b = io::vtk_compressed_block(v.data(), v.size() * sizeof(double));
  EXPECT_EQ(word(b, 0), 3U);
  EXPECT_EQ(word(b, 8), 32768U);
  EXPECT_EQ(word(b, 16), 80000U - 2 * 32768U);
  std::size_t used = 0;
  const std::string raw = inflate(b, &used);
  EXPECT_EQ(used, b.size());
  ASSERT_EQ(raw.size(), v.size() * sizeof(double));
  EXPECT_EQ(std::memcmp(raw.data(), v.data(), raw.size()), 0);
  // A whole number of blocks: the last one is full, which the header says with 0.
  const std::string exact = io::vtk_compressed_block(v.data(), 2 * 32768);
  EXPECT_EQ(word(exact, 0), 2U);
  EXPECT_EQ(word(exact, 16), 0U);
  EXPECT_EQ(inflate(exact).size(), 2U * 32768U);
  // An empty array has no blocks.
  EXPECT_EQ(word(io::vtk_compressed_block(nullptr, 0), 0), 0U);
}

TEST(VtkXml, ArraysAreFoundAtTheirOffsets) {
  io::VtkXmlFile f("PolyData");
  f.text("<Piece NumberOfPoints=\"0\">\n<CellData>\n");
  f.array("a", 1, std::vector<std::int64_t>{1, -2, 3});
  f.array("b", 3, std::vector<double>{0.5, 1.5, 2.5});
  f.text("</CellData>\n</Piece>\n");
  const std::string file = f.finish();
  EXPECT_NE(file.find("compressor=\"vtkZLibDataCompressor\""), std::string::npos);
  EXPECT_NE(file.find("header_type=\"UInt64\""), std::string::npos);
  const std::size_t data = file.find("<AppendedData encoding=\"raw\">\n_") + 31;
  const std::regex off("Name=\"b\" NumberOfComponents=\"3\" format=\"appended\" offset=\"([0-9]+)\"");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(file, m, off));
  const std::string b = inflate(file.substr(data + std::stoul(m[1])));
  std::vector<double> back(3);
  ASSERT_EQ(b.size(), sizeof(double) * 3);
  std::memcpy(back.data(), b.data(), b.size());
  EXPECT_EQ(back, (std::vector<double>{0.5, 1.5, 2.5}));
  const std::string a = inflate(file.substr(data));  // the first array is at offset 0
  std::int64_t first = 0;
  std::memcpy(&first, a.data() + 8, sizeof first);
  EXPECT_EQ(first, -2);
  EXPECT_EQ(file.substr(file.size() - 28), "\n</AppendedData>\n</VTKFile>\n");
}
