// Fuzz target: a sweep file, loaded and expanded into its runs. The shipped configs are copied
// beside it once, so that `base: ../configs/NAME.yaml` resolves as in experiments/sweeps/.
#include <filesystem>

#include "fuzz_support.hpp"
#include "passivearm/experiments/reproduce.hpp"
#include "passivearm/experiments/sweep.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace passivearm;
  static const bool copied = [] {
    namespace fs = std::filesystem;
    fs::copy(experiments::DefaultConfigsDir(), fuzz::WorkDir() / "configs",
             fs::copy_options::overwrite_existing | fs::copy_options::recursive);
    return true;
  }();
  (void)copied;
  const std::string path = fuzz::WriteInput(data, size, "sweeps/fuzz.yaml");
  return fuzz::ExpectOnlyDocumentedErrors([&] {
    const experiments::SweepSpec spec = experiments::LoadSweepFile(path);
    experiments::ExpandSweep(spec);
  });
}
