// geometry.bin's preamble and its reader (geometry_file.hpp, docs/scenario.md "Geometry").
#include "geometry_file.hpp"

#include <bit>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>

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
  for (const LinkModel& l : model.links)
    h["links"].push_back({{"name", l.name}, {"kind", l.isTether() ? "tether" : "rigid"}});
  h["bodies"] = nlohmann::json::array();
  for (int k : layout.bodies()) {
    const RigidModel& rm = model.links[k].rigid;
    const BodyBox box = bodyBox(rm);
    h["bodies"].push_back({{"name", model.links[k].name},
                           {"link", k},
                           {"mass_kg", rm.mass},
                           {"box_m", vecJson(box.size_m)},
                           {"box_quat_body", quatJson(box.body_from_box)},
                           {"center_of_mass_body_m", vecJson(box.center_of_mass_B)}});
  }
  h["tethers"] = nlohmann::json::array();
  for (int k : layout.tethers()) {
    const TetherModel& tm = model.links[k].tether;
    const ModalIntegrals& mi = tm.modal();
    h["tethers"].push_back({{"name", model.links[k].name},
                            {"link", k},
                            {"ea_n", tm.ea},
                            {"density_kg_per_m", tm.density},
                            {"tension_only", tm.tension_only},
                            {"modes", {mi.nx, mi.ny, mi.nz}}});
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

GeometryFile readGeometryFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw GeometryFileError("cannot open " + path + ": " + std::strerror(errno));
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  in.seekg(0);
  auto fail = [&](const std::string& why) { throw GeometryFileError(path + ": " + why); };
  char magic[kMagicBytes];
  uint64_t header_bytes = 0;
  if (size < static_cast<std::streamoff>(kMagicBytes + kLengthBytes) ||
      !in.read(magic, kMagicBytes) || std::memcmp(magic, kGeometryMagic, kMagicBytes) != 0)
    fail("not a tethys geometry file (no 'tethys-geometry' magic)");
  char len[kLengthBytes];
  in.read(len, kLengthBytes);
  std::memcpy(&header_bytes, len, kLengthBytes);
  const uint64_t data_start = kMagicBytes + kLengthBytes + header_bytes;
  if (header_bytes > kMaxHeaderBytes || data_start > static_cast<uint64_t>(size))
    fail("the header's length (" + std::to_string(header_bytes) + " bytes) exceeds the file");
  GeometryFile g;
  g.header_json.resize(header_bytes);
  if (!in.read(g.header_json.data(), static_cast<std::streamsize>(header_bytes)))
    fail("cannot read the header");
  const nlohmann::json h = nlohmann::json::parse(g.header_json, nullptr, false);
  if (h.is_discarded() || !h.is_object()) fail("the header is not a JSON object");
  if (h.value("format", "") != "tethys-geometry" || !h.contains("version") ||
      !h["version"].is_number_integer() || h["version"].get<long>() != kGeometryFormatVersion)
    fail("not version " + std::to_string(kGeometryFormatVersion) + " of the geometry format");
  if (!h.contains("record_doubles") || !h["record_doubles"].is_number_integer() ||
      h["record_doubles"].get<long>() < 1 || h["record_doubles"].get<long>() > (1L << 28))
    fail("record_doubles is not a positive count");
  g.record_size = h["record_doubles"].get<int>();
  if (!h.contains("fields") || !h["fields"].is_array()) fail("no fields");
  for (const auto& f : h["fields"]) {
    long count = 1;
    if (!f.is_object() || !f.contains("shape") || !f["shape"].is_array() || !f.contains("offset") ||
        !f["offset"].is_number_integer())
      fail("a field without shape and offset");
    for (const auto& s : f["shape"]) {
      if (!s.is_number_integer() || s.get<long>() < 0 || s.get<long>() > g.record_size)
        fail("a field's shape is not a list of counts");
      count *= s.get<long>();
      if (count > g.record_size) fail("a field is larger than the record");
    }
    const long offset = f["offset"].get<long>();
    if (offset < 0 || offset + count > g.record_size) fail("a field lies outside the record");
  }
  const uint64_t record_bytes = 8u * static_cast<uint64_t>(g.record_size);
  const uint64_t data_bytes = static_cast<uint64_t>(size) - data_start;
  g.count = static_cast<long>(data_bytes / record_bytes);
  g.partial_record = data_bytes % record_bytes != 0;
  g.records.resize(static_cast<size_t>(g.count) * g.record_size);
  if (!in.read(reinterpret_cast<char*>(g.records.data()),
               static_cast<std::streamsize>(g.count * record_bytes)))
    fail("cannot read the records");
  return g;
}

}  // namespace tethys
