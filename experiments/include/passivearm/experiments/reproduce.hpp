// `passivearm reproduce`: the paper's experiment set, the figures and report.md with the paper's
// reported values beside the simulated ones.
#pragma once

#include <ostream>
#include <string>
#include <vector>

namespace passivearm::experiments {

struct ReproduceOptions {
  std::string output_dir = "out/reproduce";
  std::string configs_dir;  // empty: the shipped experiments/configs
  bool plots = true;        // call the plotting script (Debian's /usr/bin/python3)
  bool overwrite = false;
  int repetitions = 100;        // point-to-point repeatability runs
  int robustness_samples = 10;  // Monte Carlo runs per cell of the robustness table
};

// The config names of the paper set, in report order.
const std::vector<std::string>& PaperSet();

// Folder of the shipped configs (source tree, or the installed share folder).
std::string DefaultConfigsDir();
// share/passivearm beside the running binary's bin/ (an installed binary), or "".
std::string InstalledDataDir();
// The first folder holding `marker` among InstalledDataDir()/sub, `source` and `configured`, or "".
std::string DataDir(const std::string& sub, const std::string& marker, const std::string& source,
                    const std::string& configured);
// The shipped sweep files: `sweeps` beside the configs folder (source tree or installed).
std::string DefaultSweepsDir();

// Runs everything and writes <output_dir>/report.md; returns the exit status (0, or 1 if a run
// failed). Bad input throws.
// Reports progress and results to `out`, problems (plots not made) to `err`.
int Reproduce(const ReproduceOptions& options, std::ostream& out, std::ostream& err);

}  // namespace passivearm::experiments
