#include "passivearm/experiments/plot_command.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>

#include "passivearm/experiments/io/atomic_write.hpp"
#include "passivearm/experiments/reproduce.hpp"
#include "passivearm/model/error.hpp"
#include "text_format.hpp"

#ifndef PASSIVEARM_PYTHON_DIR
#define PASSIVEARM_PYTHON_DIR ""
#endif
#ifndef PASSIVEARM_INSTALLED_PYTHON
#define PASSIVEARM_INSTALLED_PYTHON ""
#endif

extern char** environ;

namespace passivearm::experiments {

namespace fs = std::filesystem;

std::string PythonDir() {
  const std::string dir =
      DataDir("python", "plot.py", PASSIVEARM_PYTHON_DIR, PASSIVEARM_INSTALLED_PYTHON);
  return dir.empty() ? PASSIVEARM_PYTHON_DIR : dir;
}

int RunPythonScript(const std::string& script, const std::vector<std::string>& args,
                    const std::string& log, std::ostream& problems) {
  const std::string path = (fs::path(PythonDir()) / script).string();
  if (!fs::exists(path)) {
    problems << Format(
        "passivearm: the plotting script %s is missing (installed with "
        "`cmake --install`)\n",
        path.c_str());
    return -1;
  }
  const std::string python = "/usr/bin/python3";
  std::vector<std::string> words = {python, path};
  words.insert(words.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& w : words) argv.push_back(w.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  if (!log.empty()) {
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(),
                                     O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  }
  pid_t pid = 0;
  const int spawned = posix_spawn(&pid, python.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0) {
    problems << Format("passivearm: could not start %s: %s (scripts/setup-debian.sh installs it)\n",
                       python.c_str(), std::strerror(spawned));
    return -1;
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return -1;
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

namespace {

// The script's status as the CLI's: 2 stays bad input, anything else that failed is 1.
int ExitOf(int status) { return status == 0 ? 0 : status == 2 ? 2 : 1; }

}  // namespace

int RunPlotCommand(const PlotCommand& cmd, std::ostream&, std::ostream& err) {
  if (cmd.inputs.empty()) ThrowExpected("INPUT", "at least one file or folder", "none");
  for (const std::string& in : cmd.inputs) {
    if (!fs::exists(in)) ThrowExpected("INPUT", "an existing file or folder", "'" + in + "'");
  }
  if (fs::exists(cmd.output) && !fs::is_directory(cmd.output))
    ThrowExpected("--output", "a folder", "the file '" + cmd.output + "'");
  fs::create_directories(cmd.output);
  RequireWritableFolderFor((fs::path(cmd.output) / "plot.png").string());
  std::vector<std::string> args = {"-o", cmd.output, "--"};
  args.insert(args.end(), cmd.inputs.begin(), cmd.inputs.end());
  return ExitOf(RunPythonScript("plot.py", args, "", err));
}

int RunAnimateCommand(const AnimateCommand& cmd, std::ostream&, std::ostream& err) {
  const std::string ext = fs::path(cmd.output).extension().string();
  if (ext != ".gif" && ext != ".mp4")
    ThrowExpected("--output", "a .gif or .mp4 file", "'" + cmd.output + "'");
  if (!(cmd.speed > 0.0) || !std::isfinite(cmd.speed))
    ThrowExpected("--speed", "a number > 0", Format("%g", cmd.speed));
  if (!(cmd.fps > 0.0 && cmd.fps <= 100.0))
    ThrowExpected("--fps", "0 < fps <= 100", Format("%g", cmd.fps));
  if (fs::exists(cmd.output) && !cmd.overwrite)
    ThrowExpected("--output", "a new file (or --overwrite)", "the existing '" + cmd.output + "'");
  RequireWritableFolderFor(cmd.output);
  const std::vector<std::string> args = {cmd.input,
                                         "-o",
                                         cmd.output,
                                         "--speed",
                                         Format("%.17g", cmd.speed),
                                         "--fps",
                                         Format("%.17g", cmd.fps)};
  return ExitOf(RunPythonScript("animate.py", args, "", err));
}

}  // namespace passivearm::experiments
