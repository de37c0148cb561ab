// The geometry record (include/tethys/geometry.hpp) against the time series and against closed
// forms: its angles are the time series' to 1e-12 deg, each tether's points are its shape from
// the modal coordinates written out by hand (U_1 = xi, V_j = sqrt(2) sin(j pi xi), eq. 4), its
// tension EA eps of eq. (18) from the same, a tether's tip is its child's joint, and the ECI
// fields are the orbital ones turned by the frame. Then the file: what RunWriter writes
// readGeometryFile reads back, a file cut short keeps its complete records, and a file that is
// not one is refused.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "../support/paper_systems.hpp"
#include "../support/scenario_text.hpp"
#include "run/geometry_file.hpp"
#include "run/run_results.hpp"
#include "tethys/geometry.hpp"
#include "tethys/orbit.hpp"
#include "tethys/outputs.hpp"
#include "tethys/scenario.hpp"
#include "tethys/simulate.hpp"

namespace tethys {
namespace {

namespace fs = std::filesystem;

Quat quatAt(const double* q) {
  return Quat(q[0], q[1], q[2], q[3]);
}
Vec3 vecAt(const double* v) {
  return Vec3(v[0], v[1], v[2]);
}

// Fig. 5's station system with two modes per direction, free, the tether started bent in and
// out of the plane and stretched, so that every term of the shape is exercised.
Model deflectedStss() {
  SystemSpec spec = testing::stss3(2000.0, 2, FirstLinkMode::kFree);
  LinkInitial& ic = spec.links[1].initial;
  ic.pitch = 0.2;
  ic.roll = -0.1;
  ic.longitudinal = {0.05, -0.01};
  ic.in_plane = {3.0, -1.5};
  ic.out_of_plane = {-2.0, 0.7};
  spec.links[0].initial.yaw = 0.3;
  spec.links[2].initial.roll = 0.4;
  return compile(spec);
}

struct Recorded {
  std::vector<std::vector<double>> rows, records;
};

Recorded record(const Model& model, const GeometryLayout& layout, double duration) {
  const OutputTable table(model);
  Workspace ws(model);
  SimulationSpec sim;
  sim.duration = duration;
  sim.output_interval = 20.0;
  Recorded out;
  OutputState state;  // shared by the row and the record, and carried to the next row
  SimulationCallbacks cb;
  cb.output = [&](double t, const double* y) {
    std::vector<double> row, rec(layout.recordSize());
    table.row(model, ws, t, y, row, &state);
    layout.record(model, ws, t, rec.data(), &state);
    out.rows.push_back(row);
    out.records.push_back(rec);
    return true;
  };
  const SimulationResult r = simulate(model, sim, initialState(model), cb);
  EXPECT_TRUE(r.ok) << r.error;
  return out;
}

TEST(Geometry, AgreesWithTheTimeSeriesAndTheClosedFormShapes) {
  const Model model = deflectedStss();
  const GeometryLayout layout(model, 17);
  const OutputTable table(model);
  const Recorded run = record(model, layout, 600.0);
  ASSERT_EQ(run.rows.size(), 31u);
  auto col = [&](const std::vector<double>& row, const std::string& name) {
    const int i = table.index(name);
    EXPECT_GE(i, 0) << name;
    return row[i];
  };
  const int body_q = layout.field("body_quat").offset,
            body_r = layout.field("body_position_m").offset;
  const int points = layout.field("tether_points_m").offset;
  const int tension = layout.field("tether_tension_n").offset;
  const int frame_q = layout.field("orbital_frame_quat_eci").offset;
  const TetherModel& tm = model.links[1].tether;
  double worst_angle = 0, worst_point = 0, worst_tension = 0, worst_joint = 0, worst_eci = 0;
  for (size_t r = 0; r < run.rows.size(); ++r) {
    const std::vector<double>& row = run.rows[r];
    const double* g = run.records[r].data();
    EXPECT_EQ(g[layout.field("time_s").offset], col(row, "time_s"));
    // Bodies: the 3-2-1 angles of the record's attitude are the time series' (deg).
    for (size_t b = 0; b < layout.bodies().size(); ++b) {
      const std::string& name = model.links[layout.bodies()[b]].name;
      const Vec3 a = angles321(quatAt(g + body_q + 4 * b).toRotationMatrix()) * kRadToDeg;
      // (the column's pitch is continued through +-180 deg: equal modulo 360)
      const double pitch = col(row, name + ".pitch_deg");
      worst_angle = std::max({worst_angle, std::abs(std::remainder(a[0] - pitch, 360.0)),
                              std::abs(a[1] - col(row, name + ".roll_deg")),
                              std::abs(a[2] - col(row, name + ".yaw_deg"))});
    }
    // The tether: its axes from the time series' pitch and roll, its shape in them by hand.
    const double l = col(row, "tether.length_m");
    EXPECT_EQ(g[layout.field("tether_length_m").offset], l);
    EXPECT_EQ(g[layout.field("tether_slack").offset], col(row, "tether.slack"));
    const double* angles = g + layout.field("tether_angles_deg").offset;
    EXPECT_EQ(angles[0], col(row, "tether.vertical_angle_deg"));
    EXPECT_EQ(angles[1], col(row, "tether.pitch_deg"));
    EXPECT_EQ(angles[2], col(row, "tether.roll_deg"));
    // The line's x component in L, cos(pitch) cos(roll), is the cosine of the vertical angle.
    worst_angle = std::max(
        worst_angle, std::abs(std::cos(angles[0] * kDegToRad) -
                              std::cos(angles[1] * kDegToRad) * std::cos(angles[2] * kDegToRad)) *
                         kRadToDeg);
    const Mat3 T = rotation321(col(row, "tether.pitch_deg") * kDegToRad,
                               col(row, "tether.roll_deg") * kDegToRad, 0.0);
    const double dx[2] = {col(row, "tether.long1_m"), col(row, "tether.long2_m")};
    const double dy[2] = {col(row, "tether.inplane1_m"), col(row, "tether.inplane2_m")};
    const double dz[2] = {col(row, "tether.outplane1_m"), col(row, "tether.outplane2_m")};
    // The time series' quarter-point deflections are the same shapes (V_j(1/4), V_j(3/4)).
    for (const auto& [xi, suffix] : {std::pair{0.25, "quarter_m"}, std::pair{0.75, "3quarter_m"}}) {
      double v = 0, w = 0;
      for (int j = 0; j < 2; ++j) {
        v += std::sqrt(2.0) * std::sin((j + 1) * kPi * xi) * dy[j];
        w += std::sqrt(2.0) * std::sin((j + 1) * kPi * xi) * dz[j];
      }
      worst_point = std::max(
          {worst_point, std::abs(col(row, std::string("tether.inplane_") + suffix) - v) / l,
           std::abs(col(row, std::string("tether.outplane_") + suffix) - w) / l});
    }
    const Vec3 root = vecAt(g + points);
    for (int i = 0; i < layout.tetherPoints(); ++i) {
      const double xi = layout.xi()[i];
      // U_1 = P_1 = xi, U_2 = P_3 = (5 xi^3 - 3 xi) / 2; V_j = sqrt(2) sin(j pi xi).
      const double U[2] = {xi, 0.5 * (5 * xi * xi * xi - 3 * xi)};
      const double Ud[2] = {1.0, 0.5 * (15 * xi * xi - 3)};
      Vec3 shape(l * xi, 0, 0);
      double a = 0, b = 0, c = 0;
      for (int j = 0; j < 2; ++j) {
        const double w = (j + 1) * kPi;
        shape += Vec3(U[j] * dx[j], std::sqrt(2.0) * std::sin(w * xi) * dy[j],
                      std::sqrt(2.0) * std::sin(w * xi) * dz[j]);
        a += Ud[j] * dx[j];
        b += std::sqrt(2.0) * w * std::cos(w * xi) * dy[j];
        c += std::sqrt(2.0) * w * std::cos(w * xi) * dz[j];
      }
      const Vec3 p = vecAt(g + points + 3 * i) - root;
      worst_point = std::max(worst_point, (T.transpose() * p - shape).norm() / l);
      const double eps = a / l + (b * b + c * c) / (2 * l * l);
      worst_tension =
          std::max(worst_tension, std::abs(g[tension + i] - tm.ea * eps) / (tm.ea * 1e-4));
    }
    // The tether's tip is the subsatellite's joint (its origin): its centre of mass is 0.5 m
    // along its x axis from there (paper_systems.cpp).
    const Vec3 tip = vecAt(g + points + 3 * (layout.tetherPoints() - 1));
    const Quat q_sub = quatAt(g + body_q + 4);
    const Vec3 cm_sub =
        tip + q_sub * model.links[2].rigid.first_moment_B / model.links[2].rigid.mass;
    worst_joint = std::max(worst_joint, (vecAt(g + body_r + 3) - cm_sub).norm() / l);
    // ECI: the orbital fields turned by the frame and moved to the centre of mass.
    const Quat frame = quatAt(g + frame_q);
    const Vec3 cm = vecAt(g + layout.field("cm_position_eci_m").offset);
    for (size_t b = 0; b < layout.bodies().size(); ++b) {
      const Vec3 r_eci = vecAt(g + layout.field("body_position_eci_m").offset + 3 * b);
      worst_eci = std::max(worst_eci,
                           (r_eci - (cm + frame * vecAt(g + body_r + 3 * b))).norm() / cm.norm());
      const Quat q_eci = quatAt(g + layout.field("body_quat_eci").offset + 4 * b);
      worst_eci = std::max(worst_eci, (q_eci.toRotationMatrix() -
                                       (frame * quatAt(g + body_q + 4 * b)).toRotationMatrix())
                                          .norm());
    }
  }
  EXPECT_LT(worst_angle, 1e-12);   // [deg]
  EXPECT_LT(worst_point, 1e-12);   // of the length
  EXPECT_LT(worst_tension, 1e-9);  // of EA 1e-4 (the strain here is ~1e-4)
  EXPECT_LT(worst_joint, 1e-12);   // of the length
  EXPECT_LT(worst_eci, 1e-12);     // of the orbit radius; rotation matrices' difference
  std::printf("angle %.2e deg, points %.2e, tension %.2e, joint %.2e, ECI %.2e\n", worst_angle,
              worst_point, worst_tension, worst_joint, worst_eci);
}

// The positions are from the system's centre of mass: the mass-weighted mean of the bodies'
// centres and the tether's points (Simpson's rule over 65 points, exact for its cubic U_2 and
// within 1e-8 of its sines) is zero.
TEST(Geometry, PositionsAreFromTheCentreOfMass) {
  const Model model = deflectedStss();
  const GeometryLayout layout(model, 65);
  // The record's size docs/scenario.md's limits quote: 11 + 14 bodies + tethers (4 points + 5).
  EXPECT_EQ(layout.recordSize(), GeometryLayout::recordSize(2, 1, 65));
  EXPECT_EQ(GeometryLayout::recordSize(3, 2, 65), 11 + 14 * 3 + 2 * (4 * 65 + 5));
  const Recorded run = record(model, layout, 100.0);
  const int body_r = layout.field("body_position_m").offset;
  const int points = layout.field("tether_points_m").offset;
  for (const std::vector<double>& rec : run.records) {
    const double* g = rec.data();
    Vec3 moment = Vec3::Zero();
    double mass = 0;
    for (size_t b = 0; b < layout.bodies().size(); ++b) {
      const double m = model.links[layout.bodies()[b]].rigid.mass;
      moment += m * vecAt(g + body_r + 3 * b);
      mass += m;
    }
    const TetherModel& tm = model.links[1].tether;
    const double l = g[layout.field("tether_length_m").offset];
    const int n = layout.tetherPoints() - 1;
    for (int i = 0; i <= n; ++i) {
      const double w = (i == 0 || i == n) ? 1.0 : (i % 2 ? 4.0 : 2.0);
      moment += tm.density * l / (3.0 * n) * w * vecAt(g + points + 3 * i);
    }
    mass += tm.density * l;
    EXPECT_LT((moment / mass).norm(), 1e-8) << (moment / mass).transpose();
  }
}

TEST(Geometry, TheFileReadsBackAndACutFileKeepsItsCompleteRecords) {
  const Model model = deflectedStss();
  SimulationSpec sim;
  sim.duration = 200.0;
  sim.output_interval = 10.0;
  sim.geometry_points = 9;
  sim.geometry_stride = 3;  // records at outputs 0, 3, 6, ...: t = 0, 30, ..., 180
  const fs::path dir = fs::temp_directory_path() / "tethys_geometry_test";
  fs::remove_all(dir);
  const GeometryLayout layout(model, 9);
  const OutputTable table(model);
  std::vector<std::vector<double>> expected;
  {
    RunWriter writer(dir.string(), table.columns(), model, sim, "case.yaml");
    Workspace ws(model);
    long n = 0;
    SimulationCallbacks cb;
    cb.output = [&](double t, const double* y) {
      std::vector<double> row, rec(layout.recordSize());
      OutputState shared;
      table.row(model, ws, t, y, row, &shared);
      writer.row(row);
      writer.geometry(model, ws, t, shared);
      if (n++ % 3 == 0) {
        layout.record(model, ws, t, rec.data());
        expected.push_back(rec);
      }
      return true;
    };
    ASSERT_TRUE(simulate(model, sim, initialState(model), cb).ok);
    writer.finish("{}");
  }
  const GeometryFile g = readGeometryFile((dir / "geometry.bin").string());
  ASSERT_EQ(g.count, 7);
  ASSERT_EQ(g.record_size, layout.recordSize());
  EXPECT_FALSE(g.partial_record);
  for (long i = 0; i < g.count; ++i)
    for (int j = 0; j < g.record_size; ++j) ASSERT_EQ(g.record(i)[j], expected[i][j]);
  EXPECT_NE(g.header_json.find("\"tether_points_m\""), std::string::npos);
  EXPECT_FALSE(fs::exists(dir / "geometry.bin.partial"));

  // Cut 3.5 records short: 3 complete records are gone, the half one dropped.
  const fs::path cut = dir / "cut.bin";
  fs::copy_file(dir / "geometry.bin", cut);
  fs::resize_file(cut, fs::file_size(cut) - static_cast<uintmax_t>(3.5 * 8 * g.record_size));
  const GeometryFile c = readGeometryFile(cut.string());
  EXPECT_EQ(c.count, 3);
  EXPECT_TRUE(c.partial_record);
  for (int j = 0; j < c.record_size; ++j) EXPECT_EQ(c.record(2)[j], expected[2][j]);

  // Not geometry files: each refused with its reason.
  std::string bytes;
  {
    std::ifstream in(dir / "geometry.bin", std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  auto refusal = [&](std::string text) {
    const fs::path bad = dir / "bad.bin";
    std::ofstream(bad, std::ios::binary) << text;
    try {
      readGeometryFile(bad.string());
    } catch (const GeometryFileError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(refusal("hello").find("magic"), std::string::npos);
  std::string huge = bytes;
  huge[16 + 7] = 0x7f;  // a header length of ~9e18 bytes
  EXPECT_NE(refusal(huge).find("exceeds the file"), std::string::npos);
  std::string not_json = bytes;
  not_json[24] = '[';
  EXPECT_NE(refusal(not_json.substr(0, 200)).find("exceeds"), std::string::npos);
  EXPECT_NE(refusal(not_json).find("not a JSON object"), std::string::npos);
  std::string outside = bytes;
  const size_t rd = outside.find("\"record_doubles\":");
  ASSERT_NE(rd, std::string::npos);
  const size_t digits = outside.find_first_not_of("0123456789", rd + 17) - (rd + 17);
  ASSERT_GE(digits, 2u);  // record_doubles -> 12 (padded to the same length): fields lie outside
  outside.replace(rd + 17, digits, "12" + std::string(digits - 2, ' '));
  EXPECT_NE(refusal(outside).find("outside the record"), std::string::npos) << refusal(outside);
  fs::remove_all(dir);
}

TEST(Geometry, ScenarioKeysAreCheckedBeforeAnyWork) {
  using testing::editGoodScenario;
  using testing::errorOf;
  const std::string sim = "simulation:\n";
  auto with = [&](const std::string& keys) { return errorOf(editGoodScenario(sim, sim + keys)); };
  EXPECT_EQ(with("  geometry_points: 33\n"), "");
  EXPECT_EQ(with("  geometry_points: 0\n"), "");
  EXPECT_NE(with("  geometry_points: 1\n").find("2 to 65"), std::string::npos);
  EXPECT_NE(with("  geometry_points: 66\n").find("2 to 65"), std::string::npos);
  EXPECT_NE(with("  geometry_points: 2.5\n").find("2 to 65"), std::string::npos);
  EXPECT_NE(with("  geometry_interval_s: 15\n").find("whole multiple"), std::string::npos);
  EXPECT_EQ(with("  geometry_interval_s: 40\n"), "");
  // 1e7 rows (1e8 s at 10 s) of a 3-body record (14 + 28 + 70 doubles at 17 points): 8.3 GiB
  // with a record at every output time, refused when asked for; by default 1 in 16 (0.52 GiB).
  const std::string every = "duration_s: 1.0e8\n  geometry_interval_s: 10";
  const std::string e = errorOf(editGoodScenario("duration_s: 100", every));
  EXPECT_NE(e.find("8.3"), std::string::npos) << e;
  EXPECT_NE(e.find("GiB"), std::string::npos) << e;
  EXPECT_EQ(errorOf(editGoodScenario("duration_s: 100", "duration_s: 1.0e8")), "");
  const LoadedScenario by_default =
      parseScenario(editGoodScenario("duration_s: 100", "duration_s: 1.0e8"), "case.yaml");
  EXPECT_EQ(by_default.spec.simulation.geometry_stride, 16);
}

}  // namespace
}  // namespace tethys
