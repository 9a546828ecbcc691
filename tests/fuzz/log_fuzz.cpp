// Fuzz target: an HDF5 log (a run's result or an imported recording), read as `fit` reads it
// and converted to the identification layer's log.
#include "fuzz_support.hpp"
#include "passivearm/experiments/io/result_file.hpp"
#include "passivearm/experiments/log_conversion.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace passivearm;
  const std::string path = fuzz::WriteInput(data, size, "log.h5");
  return fuzz::ExpectOnlyDocumentedErrors([&] {
    const experiments::LogData log = experiments::ReadLog(path);
    experiments::ToIdentificationLog(log, "fuzz");
  });
}
