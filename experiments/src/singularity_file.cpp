#include "passivearm/experiments/singularity_file.hpp"

#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "io/h5_writer.hpp"
#include "passivearm/experiments/experiment.hpp"
#include "passivearm/experiments/io/config_yaml.hpp"
#include "passivearm/experiments/io/io_error.hpp"
#include "passivearm/experiments/plot_command.hpp"
#include "passivearm/experiments/runner.hpp"
#include "text_format.hpp"

namespace passivearm::experiments {

namespace fs = std::filesystem;

void WriteSingularityMap(const std::string& path, const SingularityMap& map,
                         const std::string& config, bool overwrite, const Vector& rest, int joint_a,
                         int joint_b) {
  try {
    h5::AtomicFile file(path, overwrite);
    H5::Group root = file.Root();
    h5::StringAttribute(root, "schema", "passivearm-singularity/1");
    h5::StringAttribute(root, "config", config);
    h5::StringAttribute(root, "version", Version());
    h5::StringListAttribute(root, "coordinates", map.coordinates);
    std::vector<std::string> names;
    for (const auto& c : map.choices) names.push_back(c.name);
    h5::StringListAttribute(root, "choices", names);
    H5::Group js = file.MakeGroup("/joint_space");
    h5::StringListAttribute(js, "joints",
                            {"q" + std::to_string(joint_a + 1), "q" + std::to_string(joint_b + 1)});
    h5::WriteDoubles(js, "rest", rest.data(), rest.size(), 0, "rad");
    h5::WriteDoubles(js, "axis_a", map.axis_a.data(), map.axis_a.size(), 0, "rad");
    h5::WriteDoubles(js, "axis_b", map.axis_b.data(), map.axis_b.size(), 0, "rad");
    for (const auto& c : map.choices) {
      H5::Group g = file.MakeGroup("/joint_space/" + c.name);
      h5::StringListAttribute(g, "controlled", c.controlled);
      // Row-major copies: rows follow axis_a, columns axis_b.
      const RowMatrix det = c.det_joint, measure = c.measure_joint, det_j = c.det_j_joint,
                      recursive = c.recursive_measure_joint;
      h5::WriteDoubles(g, "det_m2h1", det.data(), det.rows(), det.cols(),
                       "SI (kg m for the paper's arm)");
      h5::WriteDoubles(g, "measure", measure.data(), measure.rows(), measure.cols(), "1");
      h5::WriteDoubles(g, "recursive_measure", recursive.data(), recursive.rows(), recursive.cols(),
                       "1");
      h5::WriteDoubles(g, "det_j", det_j.data(), det_j.rows(), det_j.cols(),
                       "SI (m^2 for the paper's arm)");
    }
    if (map.axis_x.size()) {
      H5::Group ws = file.MakeGroup("/workspace");
      h5::WriteDoubles(ws, "axis_x", map.axis_x.data(), map.axis_x.size(), 0, "m");
      h5::WriteDoubles(ws, "axis_y", map.axis_y.data(), map.axis_y.size(), 0, "m");
      const char* elbows[2] = {"elbow_positive", "elbow_negative"};
      for (int e = 0; e < 2; ++e) {
        file.MakeGroup(std::string("/workspace/") + elbows[e]);
        for (const auto& c : map.choices) {
          H5::Group g = file.MakeGroup(std::string("/workspace/") + elbows[e] + "/" + c.name);
          const RowMatrix det = c.det_workspace[e], measure = c.measure_workspace[e],
                          det_j = c.det_j_workspace[e],
                          recursive = c.recursive_measure_workspace[e];
          h5::WriteDoubles(g, "det_m2h1", det.data(), det.rows(), det.cols(), "SI");
          h5::WriteDoubles(g, "measure", measure.data(), measure.rows(), measure.cols(), "1");
          h5::WriteDoubles(g, "recursive_measure", recursive.data(), recursive.rows(),
                           recursive.cols(), "1");
          h5::WriteDoubles(g, "det_j", det_j.data(), det_j.rows(), det_j.cols(), "SI");
        }
      }
    }
    file.Commit();
  } catch (const H5::Exception& e) {
    throw IoError(std::string(path) + ": HDF5 failed: " + e.getDetailMsg());
  }
}

int RunSingularityCommand(const SingularityCommand& cmd, std::ostream& report,
                          std::ostream& problems) {
  ExperimentConfig config;
  SourceMap source("(paper's arm)");
  if (!cmd.config.empty()) {
    LoadedConfig lc = LoadExperimentFile(cmd.config);
    config = lc.config;
    source = lc.source;
  } else {
    config.name = "paper_arm";
    config.initial.q = {0.0, 0.0};
    config.reference.push_back({});
  }
  const RobotConfig& robot = config.controller.model ? *config.controller.model : config.robot;
  const Model model = Model::FromDescription(robot.chain);
  std::unique_ptr<OperationalCoordinates> coords;
  if (config.controller.coordinates.empty()) {
    coords = std::make_unique<OperationalCoordinates>(OperationalCoordinates::Cartesian(model));
  } else {
    std::vector<Coordinate> c;
    for (size_t k = 0; k < config.controller.coordinates.size(); ++k) {
      c.push_back(Coordinate::Parse(config.controller.coordinates[k],
                                    "controller.coordinates[" + std::to_string(k) + "]"));
    }
    coords = std::make_unique<OperationalCoordinates>(model, c);
  }
  SingularityMapOptions o;
  // Vary the first passive joint against an active one (joints 1 and 2 of the paper's arm), so
  // that the map shows how the passive angle moves the singular set.
  int passive = -1, active = -1;
  for (int j = 0; j < model.dof(); ++j) {
    if (!model.is_active(j) && passive < 0) passive = j;
    if (model.is_active(j) && active < 0) active = j;
  }
  if (passive >= 0 && active >= 0) {
    o.joint_a = std::min(active, passive);
    o.joint_b = std::max(active, passive);
  }
  o.joint_grid = cmd.grid;
  o.workspace_grid = std::max(3, cmd.grid * 5 / 6);
  const Vector rest = InitialJointAngles(config, model, source);
  const SingularityMap map = ComputeSingularityMap(model, *coords, rest, o);
  WriteSingularityMap(cmd.output, map, EmitExperiment(config), cmd.overwrite, rest, o.joint_a,
                      o.joint_b);
  report << Format("singularity maps (%zu choices of controlled coordinates) -> %s\n",
                   map.choices.size(), cmd.output.c_str());
  if (cmd.plot) {
    const std::string png = (fs::path(cmd.output).replace_extension(".png")).string();
    if (RunPythonScript("plot.py", {"--to", png, "--", cmd.output}, "", problems) == 0) {
      report << Format("plot -> %s\n", png.c_str());
    } else {
      problems << Format("passivearm: the plot %s was not made\n", png.c_str());
    }
  }
  return 0;
}

}  // namespace passivearm::experiments
