// Internal: SHA-256 (FIPS 180-4) of a file, for the checksums `passivearm import` records.
#pragma once

#include <cstdint>
#include <string>

namespace passivearm::experiments {

// Lower-case hex digest of `data`.
std::string Sha256Hex(const std::string& data);

}  // namespace passivearm::experiments
