// DIR/geometry.bin (docs/scenario.md, "Geometry"): a 16-byte magic "tethys-geometry\n", the
// header's length in bytes as a little-endian uint64, the header (JSON, padded with spaces so that
// the records start on a multiple of 8 bytes), then one record per geometry time: record_doubles
// little-endian IEEE doubles laid out as the header's fields say (GeometryLayout). A file cut short
// (a run killed part way) holds its complete records; readers drop a trailing partial one.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "tethys/geometry.hpp"

namespace tethys {

inline constexpr char kGeometryMagic[] = "tethys-geometry\n";  // 16 bytes without the NUL
inline constexpr int kGeometryFormatVersion = 1;

/// The file's preamble: magic, length, header JSON (padded).
std::string geometryPreamble(const Model& model, const GeometryLayout& layout,
                             const std::string& scenario);

/// A geometry file that cannot be read as one (not one, truncated header, a header that does not
/// describe its records).
class GeometryFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct GeometryFile {
  std::string header_json;      // the header as written
  int record_size = 0;          // doubles per record
  long count = 0;               // complete records
  std::vector<double> records;  // count x record_size
  bool partial_record = false;  // bytes of an incomplete last record were dropped
  const double* record(long i) const { return records.data() + i * record_size; }
};

/// Reads path; every length and count is checked against the file (hostile input):
/// GeometryFileError with the reason.
GeometryFile readGeometryFile(const std::string& path);

}  // namespace tethys
