// Where each key of a config came from (file and line), and the error that names them. Free of
// YAML types, so that the builder and the runner can point at a line without knowing YAML.
#pragma once

#include <map>
#include <string>

#include "passivearm/model/error.hpp"

namespace passivearm::experiments {

// A bad config: the message is "FILE:LINE: PATH: expected X, got Y", and so is what(): it
// names the field already, so the field is not put in front of it a second time.
class ConfigError : public InvalidInput {
 public:
  ConfigError(const std::string& path, const std::string& message)
      : InvalidInput(path, message, message) {}
};

// Line numbers of every key read, by path, so that errors found later (when core objects are
// built) can still point at the right line.
class SourceMap {
 public:
  explicit SourceMap(std::string file = "") : file_(std::move(file)) {}
  void Note(const std::string& path, int line) { lines_[path] = line; }
  bool Knows(const std::string& path) const { return lines_.count(path) > 0; }
  // The file writes this key (or the list it is an entry of).
  bool Written(const std::string& path) const;
  // The line of `path` or of its closest recorded ancestor; 0 if none.
  int LineOf(const std::string& path) const;
  const std::string& file() const { return file_; }
  // "FILE:LINE: " prefix for `path`.
  std::string Where(const std::string& path) const;
  [[noreturn]] void Fail(const std::string& path, const std::string& message) const;

 private:
  std::string file_;
  std::map<std::string, int> lines_;
};

}  // namespace passivearm::experiments
