// geometry.bin's preamble and its reader (geometry_file.hpp, docs/scenario.md "Geometry").
#include "run/geometry_file.hpp"
#include <array>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <bit>
#include <cerrno>
#include <cstring>
#include <nlohmann/json.hpp>
#include <set>

#include "tethys/model.hpp"
#include "tethys/version.hpp"

namespace tethys {

static_assert(std::endian::native == std::endian::little, "geometry.bin is little-endian");
static_assert(sizeof(kGeometryMagic) == 17);

namespace {

constexpr size_t kMagicBytes = 16, kLengthBytes = 8;
constexpr uint64_t kMaxHeaderBytes = 64u << 20;  // a header this size describes 1e5 links

nlohmann::json quatJson(const Quat& q) {
  return {q.w(), q.x(), q.y(), q.z()};
}
nlohmann::json vecJson(const Vec3& v) {
  return {v.x(), v.y(), v.z()};
}

}  // namespace

std::string geometryPreamble(const Model& model, const GeometryLayout& layout,
                             const std::string& scenario) {
  nlohmann::json h;
  h["format"] = "tethys-geometry";
  h["version"] = kGeometryFormatVersion;
  h["tethys_version"] = version();
  h["name"] = model.name;
  h["scenario"] = scenario;
  h["byte_order"] = "little";
  h["record_doubles"] = layout.recordSize();
  h["orbital_frame"] =
      model.pinned() ? "local orbital frame of the pinned first link's orbit (the time series' "
                       "angles' frame), origin at the system's centre of mass"
                     : "local orbital frame of the centre of mass's osculating orbit (the time "
                       "series' angles' frame), origin at the system's centre of mass";
  h["fields"] = nlohmann::json::array();
  for (const GeometryField& f : layout.fields())
    h["fields"].push_back({{"name", f.name},
                           {"unit", f.unit},
                           {"meaning", f.meaning},
                           {"shape", f.shape},
                           {"offset", f.offset}});
  h["xi"] = layout.xi();
  h["links"] = nlohmann::json::array();
  for (const LinkModel& l : layout.links())
    h["links"].push_back({{"name", l.name}, {"kind", l.kindName()}});
  h["bodies"] = nlohmann::json::array();
  for (int k : layout.bodies()) {
    const RigidModel& rm = layout.links()[k].rigid;
    const BodyBox box = bodyBox(rm);
    h["bodies"].push_back({{"name", layout.links()[k].name},
                           {"link", k},
                           {"mass_kg", rm.mass},
                           {"box_m", vecJson(box.size_m)},
                           {"box_quat_body", quatJson(box.body_from_box)},
                           {"center_of_mass_body_m", vecJson(box.center_of_mass_B)}});
  }
  h["tethers"] = nlohmann::json::array();
  for (int k : layout.tethers()) {
    const TetherModel& tm = layout.links()[k].tether;
    const bool beads = layout.links()[k].isBeads();  // (a bead tether: no modes, theory.md 15)
    const std::array<int, 3> modes =
        beads ? std::array<int, 3>{0, 0, 0}
              : std::array<int, 3>{tm.modal().nx, tm.modal().ny, tm.modal().nz};
    h["tethers"].push_back({{"name", layout.links()[k].name},
                            {"link", k},
                            {"ea_n", tm.ea},
                            {"density_kg_per_m", tm.density},
                            {"tension_only", tm.tension_only},
                            {"model", beads ? "beads" : "modes"},
                            {"beads", tm.beads},
                            {"modes", modes}});
  }
  h["orbit"] = {{"mu_m3_s2", model.orbit.mu()},
                {"period_s", model.orbit.period()},
                {"semi_major_axis_m", model.orbit.semiMajorAxis()},
                {"pinned", model.pinned()},
                {"earth_radius_m", kEarthRadius}};
  std::string text = h.dump();
  // Records start on a multiple of 8 bytes.
  while ((kMagicBytes + kLengthBytes + text.size()) % 8 != 0) text += ' ';
  std::string out(kGeometryMagic, kMagicBytes);
  const uint64_t n = text.size();
  char len[kLengthBytes];
  std::memcpy(len, &n, kLengthBytes);
  out.append(len, kLengthBytes);
  out += text;
  return out;
}

GeometryReader::GeometryReader(const std::string& path) : path_(path) {
  auto fail = [&](const std::string& why) { throw GeometryFileError(path + ": " + why); };
  // (O_NONBLOCK: a FIFO under the name must not hang the open; it is refused below)
  fd_ = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0) throw GeometryFileError("cannot open " + path + ": " + std::strerror(errno));
  struct stat st {};
  if (::fstat(fd_, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd_);
    fd_ = -1;
    fail("not a regular file");
  }
  try {
    readHeader(static_cast<uint64_t>(st.st_size));
  } catch (...) {
    ::close(fd_);
    fd_ = -1;
    throw;
  }
}

GeometryReader::~GeometryReader() {
  if (fd_ >= 0) ::close(fd_);
}

void GeometryReader::readBytes(uint64_t offset, void* out, uint64_t bytes) const {
  auto* p = static_cast<char*>(out);
  while (bytes > 0) {
    const ssize_t n = ::pread(fd_, p, bytes, static_cast<off_t>(offset));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0)
      throw GeometryFileError(path_ + ": cannot read " + std::to_string(bytes) + " bytes at " +
                              std::to_string(offset) +
                              (n < 0 ? std::string(": ") + std::strerror(errno) : ""));
    p += n;
    offset += static_cast<uint64_t>(n);
    bytes -= static_cast<uint64_t>(n);
  }
}

void GeometryReader::readHeader(uint64_t size) {
  auto fail = [&](const std::string& why) { throw GeometryFileError(path_ + ": " + why); };
  char magic[kMagicBytes];
  uint64_t header_bytes = 0;
  if (size < kMagicBytes + kLengthBytes)
    fail("not a tethys geometry file (shorter than its 'tethys-geometry' magic and length)");
  readBytes(0, magic, kMagicBytes);
  if (std::memcmp(magic, kGeometryMagic, kMagicBytes) != 0)
    fail("not a tethys geometry file (no 'tethys-geometry' magic)");
  readBytes(kMagicBytes, &header_bytes, kLengthBytes);
  data_start_ = kMagicBytes + kLengthBytes + header_bytes;
  if (header_bytes > kMaxHeaderBytes || data_start_ > size)
    fail("the header's length (" + std::to_string(header_bytes) + " bytes) exceeds the file");
  header_json_.resize(header_bytes);
  readBytes(kMagicBytes + kLengthBytes, header_json_.data(), header_bytes);
  const nlohmann::json h = nlohmann::json::parse(header_json_, nullptr, false);
  if (h.is_discarded() || !h.is_object()) fail("the header is not a JSON object");
  if (h.value("format", "") != "tethys-geometry" || !h.contains("version") ||
      !h["version"].is_number_integer() || h["version"].get<long>() != kGeometryFormatVersion)
    fail("not version " + std::to_string(kGeometryFormatVersion) + " of the geometry format");
  if (!h.contains("record_doubles") || !h["record_doubles"].is_number_integer() ||
      h["record_doubles"].get<long>() < 1 || h["record_doubles"].get<long>() > (1L << 28))
    fail("record_doubles is not a positive count");
  record_size_ = h["record_doubles"].get<int>();
  if (!h.contains("fields") || !h["fields"].is_array()) fail("no fields");
  std::set<std::string> names;
  for (const auto& f : h["fields"]) {
    long count = 1;
    if (!f.is_object() || !f.contains("name") || !f["name"].is_string() || !f.contains("shape") ||
        !f["shape"].is_array() || !f.contains("offset") || !f["offset"].is_number_integer())
      fail("a field without a name, shape and offset");
    if (!names.insert(f["name"].get<std::string>()).second)
      fail("field " + f["name"].get<std::string>() + " is given twice");
    for (const auto& s : f["shape"]) {
      if (!s.is_number_integer() || s.get<long>() < 0 || s.get<long>() > record_size_)
        fail("a field's shape is not a list of counts");
      count *= s.get<long>();
      if (count > record_size_) fail("a field is larger than the record");
    }
    const long offset = f["offset"].get<long>();
    if (offset < 0 || offset + count > record_size_) fail("a field lies outside the record");
  }
  if (!names.count("time_s")) fail("no field time_s");
  const uint64_t data_bytes = size - data_start_;
  count_ = static_cast<long>(data_bytes / recordBytes());
  partial_record_ = data_bytes % recordBytes() != 0;
}

void GeometryReader::readRecords(long first, long count, double* out) const {
  if (first < 0 || count < 0 || first + count > count_)
    throw std::out_of_range("geometry records " + std::to_string(first) + " + " +
                            std::to_string(count));
  readBytes(data_start_ + static_cast<uint64_t>(first) * recordBytes(), out,
            static_cast<uint64_t>(count) * recordBytes());
}

GeometryFile readGeometryFile(const std::string& path) {
  const GeometryReader reader(path);
  GeometryFile g;
  g.header_json = reader.headerJson();
  g.record_size = reader.recordSize();
  g.count = reader.count();
  g.partial_record = reader.partialRecord();
  g.records.resize(static_cast<size_t>(g.count) * g.record_size);
  if (g.count > 0) reader.readRecords(0, g.count, g.records.data());
  return g;
}

}  // namespace tethys
