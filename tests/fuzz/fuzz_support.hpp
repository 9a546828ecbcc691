// What every fuzz target shares. The loaders read paths, so each input is first written to a
// file in a folder private to the process; and a bad input may end only in the documented
// errors (InvalidInput: the user's mistake, exit 2; IoError: a file that cannot be read or
// written, exit 1). Any other exception is a finding and aborts, as a crash or a sanitizer
// report does.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "passivearm/experiments/io/io_error.hpp"
#include "passivearm/model/error.hpp"
#include "scratch_directory.hpp"

namespace passivearm::fuzz {

// The process's own folder under the temporary directory (removed at exit), made on first use.
inline const std::filesystem::path& WorkDir() {
  static const std::filesystem::path dir = testing::ScratchDirectory("fuzz");
  return dir;
}

// Writes `size` bytes to WorkDir()/name and returns the path.
inline std::string WriteInput(const uint8_t* data, size_t size, const std::string& name) {
  const std::filesystem::path path = WorkDir() / name;
  std::filesystem::create_directories(path.parent_path());
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return path.string();
}

// Runs `load` on one input: returns normally on success and on the documented errors.
template <typename Load>
int ExpectOnlyDocumentedErrors(Load&& load) {
  try {
    load();
  } catch (const InvalidInput&) {
  } catch (const experiments::IoError&) {
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz: undocumented exception: %s\n", e.what());
    std::abort();
  } catch (...) {
    std::fprintf(stderr, "fuzz: undocumented exception of unknown type\n");
    std::abort();
  }
  return 0;
}

}  // namespace passivearm::fuzz
