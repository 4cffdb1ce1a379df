// A simulated scan of an IFC building written as the bench writes it: PLY
// with sensor origins, the truth JSON and the same points as bare x y z.
#pragma once

#include <fstream>
#include <string>

#include "ifc_test_util.h"
#include "scan2bim/formats/write_ply.h"
#include "scan2bim/sim/scene.h"
#include "scan2bim/sim/simulate.h"
#include "test_util.h"

namespace scan2bim::testing {

struct IfcScan {
  std::string dir, ply, xyz;  // all empty when the scene is unavailable
};

// Scans the exported scene of `ifc` with `so` into a fresh temp directory
// named after `tag`.
inline IfcScan SimulateIfc(const std::string& ifc, const sim::SimulateOptions& so,
                           const std::string& tag) {
  std::string why;
  const std::string scene_path = ExportedIfcScene(ifc, &why);
  if (scene_path.empty()) return {};
  const sim::SimulateResult r = sim::Simulate(sim::LoadScene(scene_path), so);
  IfcScan s;
  s.dir = TempDir(tag);
  s.ply = s.dir + "/scan.ply";
  s.xyz = s.dir + "/scan.xyz";
  WritePointCloudPly(s.ply, r.cloud);
  std::ofstream(s.dir + "/scan.truth.json") << r.truth.dump();
  std::ofstream xyz(s.xyz);
  for (const auto& p : r.cloud.points) xyz << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
  return s;
}

}  // namespace scan2bim::testing
