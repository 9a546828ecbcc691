// Fuzz target: a CSV recording and its column map. The input is MAP "\n%%\n" CSV; without the
// separator the whole input is the CSV, read with the real arm's map.
#include <string>

#include "fuzz_support.hpp"
#include "passivearm/experiments/io/csv_log.hpp"

#ifndef PASSIVEARM_SOURCE_DIR
#error "PASSIVEARM_SOURCE_DIR names the source tree (the shipped map)"
#endif

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace passivearm;
  const std::string input(reinterpret_cast<const char*>(data), size);
  const std::string separator = "\n%%\n";
  const size_t split = input.find(separator);
  std::string map = std::string(PASSIVEARM_SOURCE_DIR) + "/data/double_pendulum_c0/map.yaml";
  std::string csv;
  if (split == std::string::npos) {
    csv = fuzz::WriteInput(data, size, "log.csv");
  } else {
    map = fuzz::WriteInput(data, split, "map.yaml");
    const size_t begin = split + separator.size();
    csv = fuzz::WriteInput(data + begin, size - begin, "log.csv");
  }
  return fuzz::ExpectOnlyDocumentedErrors([&] {
    const experiments::CsvMap m = experiments::LoadCsvMap(map);
    experiments::ImportCsv({csv}, m);
  });
}
