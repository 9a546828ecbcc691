// `passivearm plot` and `passivearm animate`: figures and animations drawn by the Python scripts
// in the installed python folder (Debian's /usr/bin/python3 with matplotlib, h5py, Pillow).
#pragma once

#include <ostream>
#include <string>
#include <vector>

namespace passivearm::experiments {

// The folder of the plotting scripts: an installed binary's own (share/passivearm/python of its
// prefix), else the source tree's, else the configured install prefix's.
std::string PythonDir();

// Runs `/usr/bin/python3 DIR/SCRIPT ARGS...` without a shell (so no argument is ever parsed
// as shell text), its output into `log` when given (truncated first), else inherited. Returns
// the script's exit status, or -1 when it could not be started (the reason on `problems`).
int RunPythonScript(const std::string& script, const std::vector<std::string>& args,
                    const std::string& log, std::ostream& problems);

struct PlotCommand {
  std::vector<std::string> inputs;   // results, fits, maps, sweep folders or summaries, tables
  std::string output = "out/plots";  // folder for <stem>.png and <stem>.png.json
};

struct AnimateCommand {
  std::string input;   // a simulated result (passivearm/1)
  std::string output;  // .gif (Pillow) or .mp4 (ffmpeg)
  double speed = 1.0;  // times real time
  double fps = 25.0;   // frames per second of video, (0, 100]
  bool overwrite = false;
};

// 0 on success, 2 for bad input (the message names it), 1 when drawing failed.
int RunPlotCommand(const PlotCommand& command, std::ostream& out, std::ostream& err);
int RunAnimateCommand(const AnimateCommand& command, std::ostream& out, std::ostream& err);

}  // namespace passivearm::experiments
