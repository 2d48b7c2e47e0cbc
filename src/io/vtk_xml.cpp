#include "io/vtk_xml.hpp"

#include <fmt/format.h>
#include <zlib.h>

#include <bit>
#include <cstring>

#include "core/error.hpp"

namespace talus::io {
namespace {

static_assert(std::endian::native == std::endian::little, "the VTK files are declared LittleEndian");

// VTK's own default block size: each block is compressed alone, so a reader can inflate them apart.
constexpr std::size_t kBlockBytes = 32768;

void put_word(std::string& out, std::uint64_t v) {
  char b[sizeof v];
  std::memcpy(b, &v, sizeof v);
  out.append(b, sizeof v);
}

std::string deflate_block(const unsigned char* data, std::size_t bytes) {
  uLongf size = compressBound(static_cast<uLong>(bytes));
  std::string out(size, '\0');
  // The default level: zlib's output for a given input and level is fixed, so the files stay
  // byte-identical between runs (and after a resume).
  if (compress2(reinterpret_cast<Bytef*>(out.data()), &size, data, static_cast<uLong>(bytes),
                Z_DEFAULT_COMPRESSION) != Z_OK)
    throw RunError("zlib could not compress a VTK data block");
  out.resize(size);
  return out;
}

}  // namespace

std::string vtk_compressed_block(const void* data, std::size_t bytes) {
  const auto* p = static_cast<const unsigned char*>(data);
  const std::size_t n_blocks = (bytes + kBlockBytes - 1) / kBlockBytes;
  std::vector<std::string> blocks;
  blocks.reserve(n_blocks);
  for (std::size_t k = 0; k < n_blocks; ++k)
    blocks.push_back(deflate_block(p + k * kBlockBytes, std::min(kBlockBytes, bytes - k * kBlockBytes)));
  std::string out;
  put_word(out, n_blocks);
  put_word(out, kBlockBytes);
  put_word(out, bytes % kBlockBytes);
  for (const std::string& b : blocks) put_word(out, b.size());
  for (const std::string& b : blocks) out += b;
  return out;
}

VtkXmlFile::VtkXmlFile(std::string type) : type_(std::move(type)) {}

void VtkXmlFile::text(const std::string& xml) {
  xml_ += xml;
}

void VtkXmlFile::append(const char* vtk_type, const char* name, int components, long tuples, const void* data,
                        std::size_t bytes) {
  const std::string n_tuples = tuples < 0 ? "" : fmt::format(" NumberOfTuples=\"{}\"", tuples);
  xml_ += fmt::format(
      "<DataArray type=\"{}\" Name=\"{}\" NumberOfComponents=\"{}\"{} format=\"appended\" offset=\"{}\"/>\n",
      vtk_type, name, components, n_tuples, appended_.size());
  appended_ += vtk_compressed_block(data, bytes);
}

void VtkXmlFile::array(const char* name, int components, const std::vector<double>& v) {
  append("Float64", name, components, -1, v.data(), v.size() * sizeof(double));
}
void VtkXmlFile::array(const char* name, int components, const std::vector<std::int64_t>& v) {
  append("Int64", name, components, -1, v.data(), v.size() * sizeof(std::int64_t));
}
void VtkXmlFile::field(const char* name, const std::vector<double>& v) {
  append("Float64", name, 1, static_cast<long>(v.size()), v.data(), v.size() * sizeof(double));
}
void VtkXmlFile::field(const char* name, const std::vector<std::int64_t>& v) {
  append("Int64", name, 1, static_cast<long>(v.size()), v.data(), v.size() * sizeof(std::int64_t));
}

std::string VtkXmlFile::finish() const {
  std::string out = fmt::format(
      "<?xml version=\"1.0\"?>\n<VTKFile type=\"{}\" version=\"1.0\" byte_order=\"LittleEndian\" "
      "header_type=\"UInt64\" compressor=\"vtkZLibDataCompressor\">\n<{}>\n",
      type_, type_);
  out += xml_;
  out += fmt::format("</{}>\n<AppendedData encoding=\"raw\">\n_", type_);
  out += appended_;
  out += "\n</AppendedData>\n</VTKFile>\n";
  return out;
}

}  // namespace talus::io
