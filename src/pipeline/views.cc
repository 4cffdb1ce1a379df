#include "internal/views.h"

#include "scan2bim/formats/write_plan.h"

namespace scan2bim::pipeline::internal {

std::vector<PlanFile> MakePlans(const PointCloud& input, const ConvertResult& result,
                                const std::vector<Element>& elements, bool with_points) {
  const Frame& frame = result.model.frame;
  std::vector<PlanPoint> points;
  if (with_points) {
    points.reserve(input.size());
    for (size_t i = 0; i < input.size(); ++i) {
      const Eigen::Vector3d q = frame.ToWorking(input.points[i].cast<double>() + input.offset);
      const int32_t cls = i < result.point_class.size() ? result.point_class[i] : 0;
      points.push_back(
          {static_cast<float>(q.x()), static_cast<float>(q.y()), static_cast<float>(q.z()), cls});
    }
  }
  const std::vector<PlanStorey> storeys = PlanStoreys(elements);
  std::vector<PlanFile> out;
  for (const PlanStorey& s : storeys) {
    PlanFile f;
    f.label = "Storey " + std::to_string(s.index);
    f.file_name = "floorplan_" + std::to_string(s.index) + ".svg";
    f.svg = FloorPlanSvg(elements, s, storeys, frame, points);
    out.push_back(std::move(f));
  }
  return out;
}

std::vector<std::pair<std::string, std::string>> PlanPairs(const std::vector<PlanFile>& plans) {
  std::vector<std::pair<std::string, std::string>> out;
  for (const PlanFile& p : plans) out.emplace_back(p.label, p.svg);
  return out;
}

}  // namespace scan2bim::pipeline::internal
