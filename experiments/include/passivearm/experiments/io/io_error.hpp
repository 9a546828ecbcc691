// A file could not be read or written (HDF5 or the file system): the message names the file.
// The HDF5 layer turns every HDF5 exception into this one, so none leaves experiments/io.
#pragma once

#include <stdexcept>
#include <string>

namespace passivearm::experiments {

class IoError : public std::runtime_error {
 public:
  explicit IoError(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace passivearm::experiments
