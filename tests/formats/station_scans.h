// A simulated three-station TLS scan, split into per-station scans in scanner
// coordinates for the E57 and PTX test writers, and the reference cloud they
// must read back as (file order = station order, one origin per station).
#pragma once

#include <Eigen/Geometry>
#include <algorithm>
#include <numeric>

#include "formats/e57_test_writer.h"
#include "scan2bim/sim/simulate.h"

namespace scan2bim::testing {

struct StationScans {
  PointCloud reference;                      // sorted by station; synthetic intensity and colour
  std::vector<Eigen::Quaterniond> rotation;  // scanner -> file
  std::vector<Eigen::Vector3d> position;
  std::vector<std::vector<size_t>> members;  // reference indices per station
};

inline sim::Scene ThreeStationRoom() {
  sim::Scene s;
  s.name = "three_stations";
  sim::SceneRoom r;
  r.name = "room";
  r.polygon = {{0, 0}, {7, 0}, {7, 5}, {0, 5}};
  r.ceiling_z = 2.7;
  s.rooms.push_back(r);
  sim::SceneBox table;
  table.min = {2.0, 2.0, 0.0};
  table.max = {3.2, 2.8, 0.75};
  s.boxes = {table};
  sim::SceneDoor door;
  door.at = {1.0, 0.0};
  s.doors.push_back(door);
  for (Eigen::Vector3d p : {Eigen::Vector3d(1.8, 1.5, 1.4), Eigen::Vector3d(5.2, 3.5, 1.2),
                            Eigen::Vector3d(4.0, 1.2, 1.6)}) {
    sim::SceneStation st;
    st.position = p;
    s.stations.push_back(st);
  }
  return s;
}

inline StationScans SimulatedStations(double step_deg) {
  sim::SimulateOptions o;
  o.tls_step_deg = step_deg;
  PointCloud sim = sim::Simulate(ThreeStationRoom(), o).cloud;
  const auto& station = sim.int_fields.at("station");
  std::vector<size_t> order(sim.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return station[a] < station[b]; });
  StationScans out;
  PointCloud& ref = out.reference;
  ref.sensor_origins = sim.sensor_origins;
  for (const auto& [name, v] : sim.int_fields) ref.int_fields[name].reserve(v.size());
  out.members.resize(sim.sensor_origins.size());
  for (size_t j = 0; j < order.size(); ++j) {
    const size_t i = order[j];
    ref.points.push_back(sim.points[i]);
    ref.origin_index.push_back(station[i]);
    for (const auto& [name, v] : sim.int_fields) ref.int_fields[name].push_back(v[i]);
    // Stations 0 and 1 carry intensity, station 0 colour; station 2 neither (read as 0).
    ref.intensity.push_back(station[i] < 2 ? float(j % 1000) / 1000.f : 0.f);
    const uint8_t c = uint8_t(ref.int_fields["class"].back() * 40);
    ref.colors.push_back(station[i] == 0
                             ? std::array<uint8_t, 3>{c, uint8_t(255 - c), uint8_t(j % 256)}
                             : std::array<uint8_t, 3>{0, 0, 0});
    out.members[size_t(station[i])].push_back(j);
  }
  for (size_t k = 0; k < sim.sensor_origins.size(); ++k) {
    const double yaw = (30.0 + 70.0 * double(k)) * M_PI / 180.0, tilt = 0.02 * double(k);
    out.rotation.push_back(Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                                              Eigen::AngleAxisd(tilt, Eigen::Vector3d::UnitX())));
    out.position.push_back(sim.sensor_origins[k].cast<double>());
  }
  return out;
}

inline Eigen::Vector3d LocalPoint(const StationScans& s, size_t k, size_t j) {
  return s.rotation[k].conjugate() * (s.reference.points[j].cast<double>() - s.position[k]);
}

// Every `invalid_every`-th record of stations 0 and 1 is an extra invalid one.
inline std::vector<E57TestScan> ToE57(const StationScans& s, size_t invalid_every = 97) {
  std::vector<E57TestScan> scans;
  for (size_t k = 0; k < s.members.size(); ++k) {
    std::vector<double> x, y, z, r, az, el, inten;
    std::vector<int64_t> red, green, blue, state;
    size_t n = 0;
    for (size_t j : s.members[k]) {
      const bool add_invalid = k < 2 && ++n % invalid_every == 0;
      for (int pass = add_invalid ? 0 : 1; pass < 2; ++pass) {
        const Eigen::Vector3d p =
            pass == 0 ? Eigen::Vector3d(12.3, -4.5, 6.7) : LocalPoint(s, k, j);
        x.push_back(p.x());
        y.push_back(p.y());
        z.push_back(p.z());
        r.push_back(p.norm());
        az.push_back(std::atan2(p.y(), p.x()));
        el.push_back(std::asin(p.z() / p.norm()));
        inten.push_back(s.reference.intensity[j]);
        for (int c = 0; c < 3; ++c)
          (c == 0 ? red : c == 1 ? green : blue).push_back(s.reference.colors[j][c]);
        state.push_back(pass == 0 ? 2 : 0);
      }
    }
    E57TestScan scan;
    scan.name = "station " + std::to_string(k);
    scan.rotation = s.rotation[k];
    scan.translation = s.position[k];
    if (k == 0) {  // ScaledInteger 0.1 mm, Float intensity, 8-bit colour
      const int64_t lim = (int64_t(1) << 23) - 1;
      scan.fields = {ScaledField("cartesianX", x, 1e-4, -lim, lim),
                     ScaledField("cartesianY", y, 1e-4, -lim, lim),
                     ScaledField("cartesianZ", z, 1e-4, -lim, lim),
                     FloatField("intensity", inten, true),
                     IntegerField("colorRed", red, 0, 255),
                     IntegerField("colorGreen", green, 0, 255),
                     IntegerField("colorBlue", blue, 0, 255),
                     IntegerField("cartesianInvalidState", state, 0, 2)};
    } else if (k == 1) {  // spherical doubles, ScaledInteger intensity
      scan.fields = {FloatField("sphericalRange", r, false),
                     FloatField("sphericalAzimuth", az, false),
                     FloatField("sphericalElevation", el, false),
                     ScaledField("intensity", inten, 1e-3, 0, 1000),
                     IntegerField("sphericalInvalidState", state, 0, 2)};
    } else {  // single floats only
      scan.fields = {FloatField("cartesianX", x, true), FloatField("cartesianY", y, true),
                     FloatField("cartesianZ", z, true)};
    }
    scans.push_back(scan);
  }
  return scans;
}

// Station k as a PTX grid with a "0 0 0" no-return after every 50th point.
inline std::vector<PtxTestScan> ToPtx(const StationScans& s) {
  std::vector<PtxTestScan> scans;
  for (size_t k = 0; k < s.members.size(); ++k) {
    PtxTestScan p;
    p.rotation = s.rotation[k].toRotationMatrix();
    p.position = s.position[k];
    size_t n = 0;
    for (size_t j : s.members[k]) {
      p.local.push_back(LocalPoint(s, k, j));
      p.intensity.push_back(s.reference.intensity[j]);
      if (k == 0) p.rgb.push_back(s.reference.colors[j]);
      if (++n % 50 == 0) {
        p.local.push_back(Eigen::Vector3d::Zero());
        p.intensity.push_back(0.5f);
        if (k == 0) p.rgb.push_back({0, 0, 0});
      }
    }
    // Pad to a full grid of 10 rows.
    while (p.local.size() % 10) {
      p.local.push_back(Eigen::Vector3d::Zero());
      p.intensity.push_back(0.5f);
      if (k == 0) p.rgb.push_back({0, 0, 0});
    }
    p.rows = 10;
    p.columns = p.local.size() / 10;
    scans.push_back(p);
  }
  return scans;
}

}  // namespace scan2bim::testing
