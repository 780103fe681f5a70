// A [[map]] entry of a study file (docs/study_format.md, "Maps"): the map's computation
// (studies/map.h) and how the report shows it. Read by studies/spec/map_spec.cc.
#pragma once

#include <string>

#include "studies/map.h"

namespace obsverify {

struct MapSpec {
  std::string id;  // tables/<id>.csv|json, plots/<id>[_exact|_generic|_class].svg
  std::string label;
  MapOptions options;  // threads left 0: the runner sets them
  // `reproduce` computes and shows the map; false: only `obsverify map FILE` runs it (a map too
  // costly for the report).
  bool report = true;
  bool log_color = false;  // colours on a log scale (positive values)
  std::string section, description, title, caption, xlabel, ylabel;
  int line = 0;  // of the entry in its file
};

}  // namespace obsverify
