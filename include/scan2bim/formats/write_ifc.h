// Writing the building model as IFC4 (ADD2 TC1), an ISO 10303-21 STEP file.
#pragma once

#include <string>
#include <vector>

#include "scan2bim/core/building_model.h"
#include "scan2bim/core/element.h"

namespace scan2bim {

struct IfcExportInfo {
  std::string checksum;      // the input's checksum: seeds the deterministic GlobalIds
  std::string project_name;  // IfcProject Name (e.g. the input file's stem)
};

// model.ifc: IfcProject -> IfcSite -> IfcBuilding -> IfcBuildingStorey (one
// per Element::storey) -> IfcSpace (rooms), walls with axis, swept body and
// layer thickness, openings voiding their wall and filled by doors/windows,
// floor slabs, ceiling coverings, base quantities from the element props and
// a detection-evidence property set per element. `elements` is
// ListElements(model) (same order as the model's vectors). Geometry is in
// the working frame under a site placement that maps it to the input's axes
// (metres) when the input is z-up. Same input, same bytes. Atomic.
void WriteIfc(const std::string& path, const BuildingModel& model,
              const std::vector<Element>& elements, const IfcExportInfo& info);

}  // namespace scan2bim
