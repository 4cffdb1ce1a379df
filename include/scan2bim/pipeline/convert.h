// The convert pipeline: raw cloud -> frame -> preprocess -> planes -> classify
// -> per-point labels, and the files of a result directory.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "scan2bim/core/building_model.h"
#include "scan2bim/core/point_cloud.h"
#include "scan2bim/formats/read_cloud.h"
#include "scan2bim/stages/build_model.h"
#include "scan2bim/stages/classify.h"
#include "scan2bim/stages/detect_frame.h"
#include "scan2bim/stages/detect_openings.h"
#include "scan2bim/stages/detect_planes.h"
#include "scan2bim/stages/preprocess.h"
#include "scan2bim/stages/segment_rooms.h"
#include "scan2bim/stages/sensor_origins.h"

namespace scan2bim {

struct OutputOptions {
  // comma-separated outputs to write
  std::string formats = "obj,glb,gltf,om,ifc,ply,las,svg,html,json";
  bool plan_points = false;
  template <class V>
  void Visit(V& v) {
    v("formats", formats,
      "outputs, comma separated: obj (model.obj+mtl), glb, gltf (model.glb/.gltf), om "
      "(model.om, OpenMesh with face properties), ifc (model.ifc, IFC4), ply (labels.ply), las "
      "(labels.las, LAS 1.4), svg (floorplan_<storey>.svg), html (report.html), json "
      "(report.json)");
    v("plan_points", plan_points,
      "draw the labelled points (subsampled) faintly behind the floor plans");
  }
  void Check() const;
};

// All options of convert, one struct per stage; names are unique across them.
struct ConvertOptions {
  ReadOptions read;
  FrameOptions frame;
  OriginCheckOptions origins;
  PreprocessOptions preprocess;
  PlaneOptions planes;
  ClassifyOptions classify;
  OpeningOptions openings;
  RoomOptions rooms;
  ModelOptions model;
  OutputOptions output;

  // v(section, options) for every stage, in pipeline order.
  template <class V>
  void VisitSections(V&& v) {
    v("read", read);
    v("frame", frame);
    v("origins", origins);
    v("preprocess", preprocess);
    v("planes", planes);
    v("classify", classify);
    v("openings", openings);
    v("rooms", rooms);
    v("model", model);
    v("output", output);
  }
  void Check() const;
  nlohmann::json ToJson() const;
  // Sets the options named in a flat or sectioned JSON object; throws Error
  // naming `source` on unknown names or wrong types.
  void FromJson(const nlohmann::json& j, const std::string& source);
};

struct StageTiming {
  std::string stage;
  double seconds = 0.0;
};

struct ConvertResult {
  BuildingModel model;
  FrameResult frame;
  OriginCheck origins;  // the sensor origins kept (the file's may be defaults)
  size_t working_points = 0;
  // Virtual viewpoints placed by preprocess (input had no origins), input frame.
  std::vector<Eigen::Vector3d> virtual_viewpoints;
  std::vector<int32_t> point_class;    // per input point (PointClass)
  std::vector<int32_t> point_plane;    // per input point, plane id or -1
  std::vector<int32_t> point_element;  // per input point, element index (ListElements) or -1
  std::vector<int32_t> point_room;     // per input point, room index or -1
  std::vector<StageTiming> timings;
  std::string input_checksum;  // FileChecksum of the input file (ConvertFile only)
};

// Runs the stages on an already read cloud. Throws Error naming the stage.
ConvertResult Convert(const PointCloud& input, const ConvertOptions& options);

// The report.json document of a conversion; `extra` timings are appended.
nlohmann::json MakeReport(const PointCloud& input, const ConvertResult& result,
                          const ConvertOptions& options,
                          const std::vector<StageTiming>& extra = {});

// Writes the selected outputs into out_dir (created), each file atomically.
// Refuses to overwrite the input file.
void WriteOutputs(const std::string& out_dir, const PointCloud& input, const ConvertResult& result,
                  const ConvertOptions& options);

// Read + Convert + WriteOutputs, with read timing; returns the result.
ConvertResult ConvertFile(const std::string& input_path, const std::string& out_dir,
                          const ConvertOptions& options);

}  // namespace scan2bim
