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
inline constexpr int kGeometryFormatVersion = 2;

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

/// An open geometry file whose header is checked against the file (hostile input: every length
/// and count; not a regular file, a FIFO among them, is refused without waiting), its records
/// read one at a time, so that a file of any size is read in what its records need.
/// GeometryFileError with the reason.
class GeometryReader {
 public:
  explicit GeometryReader(const std::string& path);
  ~GeometryReader();
  GeometryReader(const GeometryReader&) = delete;
  GeometryReader& operator=(const GeometryReader&) = delete;
  const std::string& headerJson() const { return header_json_; }
  int recordSize() const { return record_size_; }  // doubles per record
  long count() const { return count_; }            // complete records
  bool partialRecord() const { return partial_record_; }
  uint64_t dataOffset() const { return data_start_; }  // [bytes] where the first record starts
  /// Records first .. first + count - 1 (within count()) into out (count x recordSize()
  /// doubles), in one read.
  void readRecords(long first, long count, double* out) const;
  /// Record i (0 <= i < count()) into out (recordSize() doubles).
  void read(long i, double* out) const { readRecords(i, 1, out); }

 private:
  void readHeader(uint64_t file_bytes);
  void readBytes(uint64_t offset, void* out, uint64_t bytes) const;
  uint64_t recordBytes() const { return 8u * static_cast<uint64_t>(record_size_); }
  std::string path_, header_json_;
  int fd_ = -1, record_size_ = 0;
  long count_ = 0;
  bool partial_record_ = false;
  uint64_t data_start_ = 0;
};

/// The whole file read (GeometryReader, every record).
GeometryFile readGeometryFile(const std::string& path);

}  // namespace tethys
