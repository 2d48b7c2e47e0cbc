#pragma once
// The VTK XML file format in its binary form: every data array in one appended block at the end of the
// file, each compressed by zlib (vtkZLibDataCompressor), which ParaView and VTK read natively and which
// is about a tenth of the size of the ASCII form.
//
// Layout (VTK's "appended raw" encoding with header_type UInt64): the XML part names each DataArray with
// format="appended" and offset = its byte position after the '_' that opens <AppendedData>. At that
// position: a header of UInt64 words [number of blocks, uncompressed block size, uncompressed size of the
// last block (0: it is full), compressed size of each block], then the zlib streams of the blocks. The
// arrays are little-endian (this machine's order; the writer refuses to build elsewhere).
#include <cstdint>
#include <string>
#include <vector>

namespace talus::io {

class VtkXmlFile {
 public:
  // `type` is the VTKFile type ("PolyData", "UnstructuredGrid").
  explicit VtkXmlFile(std::string type);
  // Raw text inside <VTKFile><type> (e.g. "<Piece ...>", "</Piece>", "<CellData>").
  void text(const std::string& xml);
  // One DataArray element whose values go to the appended block, typed by the C++ type (Float64, Int64);
  // `components` values per tuple.
  void array(const char* name, int components, const std::vector<double>& v);
  void array(const char* name, int components, const std::vector<std::int64_t>& v);
  // A DataArray of <FieldData> (one component; field data must state its number of tuples).
  void field(const char* name, const std::vector<double>& v);
  void field(const char* name, const std::vector<std::int64_t>& v);
  // The whole file.
  std::string finish() const;

 private:
  // `tuples` < 0: no NumberOfTuples attribute.
  void append(const char* vtk_type, const char* name, int components, long tuples, const void* data,
              std::size_t bytes);
  std::string type_;
  std::string xml_;
  std::string appended_;
};

// Zlib-compressed VTK data block of `bytes` raw bytes as it appears in the appended section (header and
// streams). Exposed for tests.
std::string vtk_compressed_block(const void* data, std::size_t bytes);

}  // namespace talus::io
