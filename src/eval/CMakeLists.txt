# Evaluation against ground truth: pure measures (measures.cc; ribbon windows
# in match_ribbons.cc; walls in
# measure_walls.cc), Evaluate() on plain data (evaluate.cc, its rooms part in rooms_json.cc; the report's
# elements read by model_elements.cc), its text summary
# (summary.cc), observed openings (observed_openings.cc; predictions on unlisted ones in
# unlisted_openings.cc), walls and rooms
# (observed.cc) and the file loader of
# `scan2bim evaluate` (load.cc).
add_library(scan2bim_eval STATIC
  evaluate.cc
  rooms_json.cc
  model_elements.cc
  summary.cc
  load.cc
  measures.cc
  match_ribbons.cc
  measure_walls.cc
  observed.cc
  observed_openings.cc
  unlisted_openings.cc
)
target_link_libraries(scan2bim_eval PUBLIC scan2bim_core PRIVATE scan2bim_formats)
