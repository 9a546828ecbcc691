// `passivearm singularity`: dynamic-singularity maps (Fig. 8) into one HDF5 file, schema
// "passivearm-singularity/1" (layout in docs/results.md).
#pragma once

#include <ostream>
#include <string>

#include "passivearm/control/singularity_map.hpp"

namespace passivearm::experiments {

struct SingularityCommand {
  std::string config;  // experiment config (robot, controller.model, coordinates, initial); empty:
                       // the paper's arm
  std::string output;  // .h5 file
  int grid = 241;      // joint-space points per axis (workspace: 201)
  bool overwrite = false;
  bool plot = true;  // also <output without .h5>.png via the plotting script
};

// Computes and writes the maps; returns 0. Bad input throws.
int RunSingularityCommand(const SingularityCommand& command, std::ostream& out, std::ostream& err);

// `rest` holds the joints that are not varied; joint_a and joint_b (0-based) are the map's axes.
void WriteSingularityMap(const std::string& path, const SingularityMap& map,
                         const std::string& config, bool overwrite, const Vector& rest, int joint_a,
                         int joint_b);

}  // namespace passivearm::experiments
