// `tethys view DIR [--max-frames N]`: writes DIR/view.html, one self-contained page (three.js
// and the viewer's script embedded at build time, the run's geometry packed into it) that shows
// the run in 3-D in any browser, offline (docs/viewer.md). Reads DIR/geometry.bin, or
// DIR/geometry.bin.partial of a run that is going or was killed, and DIR/summary.json if there.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>

#include "commands.hpp"
#include "run/geometry_file.hpp"
#include "scenario/regular_file.hpp"

namespace tethys::app {

extern const unsigned char kViewerPage[];
extern const unsigned long kViewerPageSize;
extern const unsigned char kViewerScript[];
extern const unsigned long kViewerScriptSize;

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

/// [bytes] of 32-bit frames in a page at most (its text is 4/3 of it): 1001 links get 400 frames.
constexpr long kViewDataBytes = 64L << 20;

std::string base64(const unsigned char* data, size_t n) {
  static const char kAlphabet[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve(4 * ((n + 2) / 3));
  for (size_t i = 0; i < n; i += 3) {
    const unsigned v =
        (data[i] << 16) | (i + 1 < n ? data[i + 1] << 8 : 0) | (i + 2 < n ? data[i + 2] : 0);
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += i + 1 < n ? kAlphabet[(v >> 6) & 63] : '=';
    out += i + 2 < n ? kAlphabet[v & 63] : '=';
  }
  return out;
}

// JSON that may sit in a <script> element: '<' appears only inside strings, where \u003c is it.
std::string scriptSafe(const json& j) {
  std::string s = j.dump();
  std::string out;
  out.reserve(s.size());
  for (char c : s) out += c == '<' ? std::string("\\u003c") : std::string(1, c);
  return out;
}

class BadGeometry : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The header's field `name` with the shape `shape` (the view command reads any file: refused
// unless it is what this version writes).
int fieldOffset(const json& header, const std::string& name, const std::vector<int>& shape) {
  for (const json& f : header["fields"])
    if (f.value("name", "") == name) {
      if (f["shape"].get<std::vector<int>>() != shape)
        throw BadGeometry("field " + name + " does not have the shape its header's counts say");
      return f["offset"].get<int>();
    }
  throw BadGeometry("no field " + name);
}

struct Packed {
  json meta;
  std::vector<double> times;
  std::vector<float> frames;
};

Packed pack(const GeometryReader& g, const json& h, long max_frames) {
  if (!h.contains("bodies") || !h["bodies"].is_array() || !h.contains("tethers") ||
      !h["tethers"].is_array() || !h.contains("xi") || !h["xi"].is_array())
    throw BadGeometry("the header has no bodies, tethers or xi");
  const int nb = static_cast<int>(h["bodies"].size()), nt = static_cast<int>(h["tethers"].size());
  const int np = static_cast<int>(h["xi"].size());
  const int o_time = fieldOffset(h, "time_s", {});
  const int o_cm = fieldOffset(h, "cm_position_eci_m", {3});
  const int o_frame = fieldOffset(h, "orbital_frame_quat_eci", {4});
  const int o_body = fieldOffset(h, "body_position_m", {nb, 3});
  const int o_quat = fieldOffset(h, "body_quat", {nb, 4});
  const int o_pts = fieldOffset(h, "tether_points_m", {nt, np, 3});
  const int o_ten = fieldOffset(h, "tether_tension_n", {nt, np});
  const int o_slack = fieldOffset(h, "tether_slack", {nt});
  const int o_len = fieldOffset(h, "tether_length_m", {nt});
  const int o_ang = fieldOffset(h, "tether_angles_deg", {nt, 3});
  std::vector<double> xi = h["xi"].get<std::vector<double>>();
  if (np < 2 || xi.front() != 0.0 || xi.back() != 1.0) throw BadGeometry("xi does not span [0, 1]");
  // The packed frame: what the page draws, in the order of `offsets`.
  json offsets;
  int floats = 0;
  auto slot = [&](const char* name, int n) {
    offsets[name] = floats;
    floats += n;
  };
  slot("body_position", 3 * nb);
  slot("body_quat", 4 * nb);
  slot("tether_root", 3 * nt);
  slot("tether_tip", 3 * nt);
  slot("tether_offset", 3 * nt * np);
  slot("tension", nt * np);
  slot("slack", nt);
  slot("length", nt);
  slot("angles", 3 * nt);
  slot("cm_eci", 3);
  slot("frame_quat_eci", 4);
  // Every stride-th record, the last one always (where a run stopped is what a user looks for):
  // at most max_frames, and at most kViewDataBytes of frames (a page a browser opens quickly).
  // Only the chosen records are read: a file of any length costs what the page holds.
  if (2L * 4L * floats > kViewDataBytes)
    throw BadGeometry("a frame of this run is " + std::to_string(4L * floats >> 20) +
                      " MB, more than a page can show (write fewer points along the tethers: "
                      "simulation.geometry_points)");
  max_frames = std::clamp(kViewDataBytes / (4L * floats), 2L, max_frames);
  const long count = g.count();
  const long stride = std::max(1L, (count + max_frames - 1) / max_frames);
  std::vector<long> chosen;
  for (long i = 0; i < count; i += stride) chosen.push_back(i);
  if (chosen.back() != count - 1) chosen.push_back(count - 1);
  Packed p;
  p.frames.reserve(chosen.size() * floats);
  std::vector<double> record(static_cast<size_t>(g.recordSize()));
  double extent = 0, t_min = 1e300, t_max = -1e300;
  for (long i : chosen) {
    g.read(i, record.data());
    const double* r = record.data();
    // (what a run writes: times that go forward, attitudes that are rotations; a file of zeros
    // or of noise is refused rather than drawn)
    if (!std::isfinite(r[o_time]) || (!p.times.empty() && r[o_time] < p.times.back()))
      throw BadGeometry("record " + std::to_string(i) + ": its time does not follow the last");
    for (int b = 0; b < nb; ++b) {
      const double* q = r + o_quat + 4 * b;
      if (!(std::abs(std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]) - 1.0) <
            1e-6))
        throw BadGeometry("record " + std::to_string(i) + ": body " + std::to_string(b) +
                          "'s attitude is not a unit quaternion");
    }
    // A tether not there yet (the piece of a cut within one, NaN until the cut: theory.md 7.4)
    // is drawn as a point at the tip of the tether before it (or at the centre of mass).
    for (int t = 0; t < nt; ++t) {
      double* pts = record.data() + o_pts + 3 * t * np;
      if (std::isfinite(pts[0])) continue;
      const double* previous_tip = t > 0 ? pts - 3 : nullptr;  // (patched already if absent)
      for (int j = 0; j < np; ++j)
        for (int c = 0; c < 3; ++c) pts[3 * j + c] = previous_tip ? previous_tip[c] : 0.0;
      std::fill(record.begin() + o_ten + t * np, record.begin() + o_ten + (t + 1) * np, 0.0);
      record[o_slack + t] = record[o_len + t] = 0.0;
      std::fill(record.begin() + o_ang + 3 * t, record.begin() + o_ang + 3 * (t + 1), 0.0);
    }
    p.times.push_back(r[o_time]);
    auto put = [&](double x) { p.frames.push_back(static_cast<float>(x)); };
    for (int k = 0; k < 3 * nb; ++k) put(r[o_body + k]);
    for (int k = 0; k < 4 * nb; ++k) put(r[o_quat + k]);
    for (int end : {0, np - 1})
      for (int t = 0; t < nt; ++t)
        for (int c = 0; c < 3; ++c) put(r[o_pts + 3 * (t * np + end) + c]);
    for (int t = 0; t < nt; ++t) {
      const double* root = r + o_pts + 3 * t * np;
      const double* tip = root + 3 * (np - 1);
      for (int j = 0; j < np; ++j)
        for (int c = 0; c < 3; ++c)
          put(root[3 * j + c] - (root[c] + xi[j] * (tip[c] - root[c])));  // off the chord
    }
    for (int k = 0; k < nt * np; ++k) {
      put(r[o_ten + k]);
      t_min = std::min(t_min, r[o_ten + k]);
      t_max = std::max(t_max, r[o_ten + k]);
    }
    for (int k = 0; k < nt; ++k) put(r[o_slack + k]);
    for (int k = 0; k < nt; ++k) put(r[o_len + k]);
    for (int k = 0; k < 3 * nt; ++k) put(r[o_ang + k]);
    for (int k = 0; k < 3; ++k) put(r[o_cm + k]);
    for (int k = 0; k < 4; ++k) put(r[o_frame + k]);
    // The chain's size: the largest diagonal of its bounding box over the run.
    double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
    auto bound = [&](const double* x) {
      for (int c = 0; c < 3; ++c) {
        lo[c] = std::min(lo[c], x[c]);
        hi[c] = std::max(hi[c], x[c]);
      }
    };
    for (int b = 0; b < nb; ++b) bound(r + o_body + 3 * b);
    for (int k = 0; k < nt * np; ++k) bound(r + o_pts + 3 * k);
    extent = std::max(extent, std::hypot(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]));
  }
  for (double x : p.frames)
    if (!std::isfinite(x)) throw BadGeometry("a value is not finite (or too large for the page)");
  json& m = p.meta;
  m["offsets"] = offsets;
  m["frame_floats"] = floats;
  m["points"] = np;
  m["xi"] = xi;
  m["bodies"] = json::array();
  for (const json& b : h["bodies"])
    m["bodies"].push_back({{"name", b.at("name")},
                           {"box_m", b.at("box_m")},
                           {"box_quat_body", b.at("box_quat_body")},
                           {"center_of_mass_body_m", b.at("center_of_mass_body_m")}});
  m["tethers"] = json::array();
  for (const json& t : h["tethers"]) m["tethers"].push_back({{"name", t.at("name")}});
  // Tension colours from 0 (or the smallest, if some is negative: compression is shown) to the
  // largest over the run.
  m["tension_range"] = {nt ? std::min(0.0, t_min) : 0.0, nt ? std::max(t_max, 1e-12) : 1.0};
  double largest_body = 0;  // [m] the largest box edge (a lone body's view is sized by it)
  for (const json& b : h["bodies"])
    for (double e : b.at("box_m").get<std::vector<double>>())
      largest_body = std::max(largest_body, e);
  m["extent_m"] = std::max({extent, 3.0 * largest_body, 1.0});
  m["period_s"] = h.at("orbit").at("period_s");
  m["earth_radius_m"] = h.at("orbit").at("earth_radius_m");
  const double span = p.times.back() - p.times.front();
  // Playing speeds [simulated s per s], and the default: the whole run in about 20 s.
  const std::vector<double> speeds = {0.1, 1, 10, 30, 100, 300, 1000, 3000, 1e4, 3e4, 1e5, 1e6};
  double best = speeds.front();
  for (double s : speeds)
    if (std::abs(std::log(s * 20.0 / std::max(span, 1e-9))) <
        std::abs(std::log(best * 20.0 / std::max(span, 1e-9))))
      best = s;
  m["speeds"] = speeds;
  m["default_speed"] = best;
  m["tube_limit"] = 50;            // more tethers than this are drawn as lines
  m["body_size_fraction"] = 0.05;  // the largest body drawn at least this part of the extent
  m["tube_radius_fraction"] = 0.005;
  m["autoplay"] = false;
  m["frame_stride"] = stride;
  return p;
}

/// [bytes] The largest summary.json read (a run writes a few kB).
constexpr long long kMaxSummaryBytes = 1 << 20;

// DIR/summary.json as a run wrote it, or null if there is none; BadSummary when something else
// is under the name (not a regular file, too large, not a run's summary).
class BadSummary : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

json readSummary(const fs::path& file) {
  std::error_code ec;
  if (!fs::exists(fs::symlink_status(file, ec))) return json();
  const detail::RegularFileRead f = detail::readRegularFile(file.string(), kMaxSummaryBytes);
  if (f.open_errno) throw BadSummary(std::string("cannot open: ") + std::strerror(f.open_errno));
  if (!f.regular) throw BadSummary("not a regular file");
  if (!f.read) throw BadSummary("more than " + std::to_string(kMaxSummaryBytes) + " bytes");
  json s = json::parse(f.text, nullptr, false);
  if (s.is_discarded() || !s.is_object()) throw BadSummary("not a JSON object");
  for (const char* key : {"status", "error"})
    if (s.contains(key) && !s[key].is_string() && !s[key].is_null())
      throw BadSummary(std::string("its ") + key + " is not text");
  if (s.contains("t_end_s") && !s["t_end_s"].is_number())
    throw BadSummary("its t_end_s is not a number");
  return s;
}

std::string statusOf(const json& summary, long records, bool partial_file, long frames,
                     long stride) {
  std::string s;
  if (partial_file || !summary.is_object()) {
    s = "incomplete: the run is going or was killed (no summary.json): " + std::to_string(records) +
        " records";
  } else {
    const std::string status =
        summary.contains("status") && summary["status"].is_string() ? summary["status"] : "";
    s = status == "completed" ? "completed" : status;
    if (summary.contains("error") && summary["error"].is_string())
      s += ": " + summary["error"].get<std::string>();
    if (summary.contains("t_end_s") && summary["t_end_s"].is_number())
      s += status == "completed" ? ""
                                 : " (results to t = " + json(summary["t_end_s"]).dump() + " s)";
  }
  if (stride > 1)
    s += "; 1 record in " + std::to_string(stride) + " shown (" + std::to_string(frames) + ")";
  return s;
}

}  // namespace

int viewCommand(const std::string& dir_text, long max_frames) {
  const fs::path dir(dir_text);
  fs::path file = dir / "geometry.bin";
  bool partial_file = false;
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) {
    file = dir / "geometry.bin.partial";
    partial_file = true;
    if (!fs::is_regular_file(file, ec)) {
      std::cerr << "tethys view: " << dir_text
                << " has no geometry.bin (a run directory of `tethys run`, with "
                   "simulation.geometry_points not 0)\n";
      return kExitBadInput;
    }
  }
  json summary;
  try {
    summary = readSummary(dir / "summary.json");
  } catch (const BadSummary& e) {
    std::cerr << "tethys view: " << (dir / "summary.json").string() << ": " << e.what()
              << " (not a run's summary)\n";
    return kExitBadInput;
  }
  try {
    const GeometryReader g(file.string());
    if (g.count() == 0) throw BadGeometry("no complete record");
    const json header = json::parse(g.headerJson());
    Packed p = pack(g, header, max_frames);
    p.meta["title"] = header.value("name", "run") + "  (" + header.value("scenario", "") + ")";
    p.meta["status"] = statusOf(summary, g.count(), partial_file, static_cast<long>(p.times.size()),
                                p.meta["frame_stride"].get<long>());
    const std::string page(reinterpret_cast<const char*>(kViewerPage), kViewerPageSize);
    const std::string script(reinterpret_cast<const char*>(kViewerScript), kViewerScriptSize);
    std::string data = "<script id=\"tethys-meta\" type=\"application/json\">" +
                       scriptSafe(p.meta) + "</script>\n";
    data += "<script id=\"tethys-times\" type=\"application/octet-stream\">";
    data += base64(reinterpret_cast<const unsigned char*>(p.times.data()),
                   p.times.size() * sizeof(double));
    data += "</script>\n<script id=\"tethys-frames\" type=\"application/octet-stream\">";
    data += base64(reinterpret_cast<const unsigned char*>(p.frames.data()),
                   p.frames.size() * sizeof(float));
    data += "</script>";
    const size_t at_data = page.find("@TETHYS_DATA@"), at_script = page.find("@TETHYS_SCRIPT@");
    if (at_data == std::string::npos || at_script == std::string::npos || at_script < at_data)
      throw std::logic_error("the viewer page template has lost its markers");
    std::string html = page.substr(0, at_data) + data;
    html += page.substr(at_data + 13, at_script - at_data - 13);
    html += script;
    html += page.substr(at_script + 15);
    return writeOutput("tethys view", dir.string(), "view.html", html);
  } catch (const GeometryFileError& e) {
    std::cerr << "tethys view: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const BadGeometry& e) {
    std::cerr << "tethys view: " << file.string() << ": " << e.what() << "\n";
    return kExitBadInput;
  } catch (const json::exception& e) {
    std::cerr << "tethys view: " << file.string() << ": the header does not describe a run ("
              << e.what() << ")\n";
    return kExitBadInput;
  }
}

}  // namespace tethys::app
