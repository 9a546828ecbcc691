// Places for a test's files: one folder per test process in the system's temporary directory,
// named with the process id (so two test runs at once, or ctest -j, never share a path), and
// removed when the process ends.
#pragma once

#include <unistd.h>

#include <filesystem>
#include <string>
#include <system_error>

namespace passivearm::testing {

namespace internal {

class ProcessScratch {
 public:
  ProcessScratch()
      : root_(std::filesystem::temp_directory_path() /
              ("passivearm_test_" + std::to_string(::getpid()))) {
    std::filesystem::create_directories(root_);
  }
  ~ProcessScratch() {
    std::error_code ignored;  // a destructor at exit: nothing to report to
    std::filesystem::remove_all(root_, ignored);
  }
  const std::filesystem::path& root() const { return root_; }

 private:
  std::filesystem::path root_;
};

inline const ProcessScratch& Scratch() {
  static const ProcessScratch scratch;
  return scratch;
}

}  // namespace internal

// A path in the process's folder with nothing at it (for outputs the code under test creates).
inline std::filesystem::path ScratchPath(const std::string& name) {
  const std::filesystem::path path = internal::Scratch().root() / name;
  std::filesystem::remove_all(path);
  return path;
}

// An empty folder in the process's folder.
inline std::filesystem::path ScratchDirectory(const std::string& name) {
  const std::filesystem::path dir = ScratchPath(name);
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace passivearm::testing
