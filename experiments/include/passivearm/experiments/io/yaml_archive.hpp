// The strict YAML archive: every key must be known, every value of the right type and range,
// and every error names the file, the line and the key path ("controller.pole"). Options
// structs describe themselves once (Serialize, Drake's pattern); YamlReadArchive reads them with
// the struct's own values as defaults, YamlWriteArchive writes every field back. The only
// public header of passivearm with yaml-cpp types, with config_yaml.hpp beside it.
#pragma once

#include <yaml-cpp/yaml.h>

#include <cstddef>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <type_traits>
#include <vector>

#include "passivearm/experiments/source_map.hpp"
#include "passivearm/model/named_enum.hpp"

namespace passivearm::experiments {

// A map node being read. Get*() mark keys as known; Finish() rejects the rest.
class YamlMap {
 public:
  YamlMap(const YAML::Node& node, std::string path, SourceMap* source);

  bool Has(const std::string& key) const;
  YAML::Node Node(const std::string& key) const;  // the raw child (marks the key used)
  std::string PathOf(const std::string& key) const;

  double GetDouble(const std::string& key, double fallback);
  double RequireDouble(const std::string& key);
  int GetInt(const std::string& key, int fallback);
  long GetLong(const std::string& key, long fallback);
  std::uint64_t GetUint64(const std::string& key, std::uint64_t fallback);
  bool GetBool(const std::string& key, bool fallback);
  std::string GetString(const std::string& key, const std::string& fallback);
  std::string RequireString(const std::string& key);
  std::vector<double> GetDoubles(const std::string& key, const std::vector<double>& fallback);
  std::vector<std::string> GetStrings(const std::string& key,
                                      const std::vector<std::string>& fallback);
  // One of `choices`.
  std::string GetChoice(const std::string& key, const std::string& fallback,
                        const std::vector<std::string>& choices);
  // Sub-map (empty map if absent).
  YamlMap GetMap(const std::string& key);
  // Sequence of maps.
  std::vector<YamlMap> GetMapList(const std::string& key);

  // Throws for any key not read.
  void Finish() const;
  const std::string& path() const { return path_; }
  SourceMap* source() const { return source_; }
  int line() const { return line_; }

  [[noreturn]] void Fail(const std::string& key, const std::string& message) const;

 private:
  YAML::Node node_;
  std::string path_;
  SourceMap* source_;
  int line_ = 0;
  mutable std::set<std::string> used_;
};

// Reads an Options struct through its Serialize(): every visited key is optional and defaults
// to the field's current value (the struct's in-class default), enums by name, and the map's
// Finish() (by the caller) rejects keys no struct visited.
class YamlReadArchive {
 public:
  explicit YamlReadArchive(YamlMap* map) : map_(map) {}
  void Visit(const char* key, double* v) { *v = map_->GetDouble(key, *v); }
  void Visit(const char* key, int* v) { *v = map_->GetInt(key, *v); }
  void Visit(const char* key, long* v) { *v = map_->GetLong(key, *v); }
  void Visit(const char* key, std::uint64_t* v) { *v = map_->GetUint64(key, *v); }
  void Visit(const char* key, bool* v) { *v = map_->GetBool(key, *v); }
  void Visit(const char* key, std::string* v) { *v = map_->GetString(key, *v); }
  void Visit(const char* key, std::vector<double>* v) { *v = map_->GetDoubles(key, *v); }
  void Visit(const char* key, std::vector<std::string>* v) { *v = map_->GetStrings(key, *v); }
  template <typename E, std::enable_if_t<std::is_enum_v<E>, int> = 0>
  void Visit(const char* key, E* v) {
    std::vector<std::string> names;
    for (const auto& entry : EnumNames(*v)) names.push_back(entry.name);
    const std::string chosen = map_->GetChoice(key, NameOf(*v), names);
    for (const auto& entry : EnumNames(*v))
      if (chosen == entry.name) *v = entry.value;
  }
  // Every field of `options`, at this level of the map.
  template <typename T>
  void Read(T* options) {
    options->Serialize(this);
  }

 private:
  YamlMap* map_;
};

// Writes a string as yaml-cpp's `e << text` does. yaml-cpp tests every string it writes, character
// by character, against its rules for plain scalars (about 20 000 instructions a string; a
// resolved config writes some 150). A name (letters, digits and '_', not starting with a digit,
// at most 1024 characters, not one of YAML's nulls) passes them all, so it is written plain
// directly: the same text without the test. Anything else goes through yaml-cpp's test.
void WriteText(YAML::Emitter& e, const std::string& text);
void WriteText(YAML::Emitter& e, const char* text);

// YAML::Emitter with every string written by WriteText; all else as the base class writes it.
class ConfigEmitter : public YAML::Emitter {};

template <typename T>
ConfigEmitter& operator<<(ConfigEmitter& e, const T& value) {
  static_cast<YAML::Emitter&>(e) << value;
  return e;
}
inline ConfigEmitter& operator<<(ConfigEmitter& e, const char* text) {
  WriteText(e, text);
  return e;
}
inline ConfigEmitter& operator<<(ConfigEmitter& e, const std::string& text) {
  WriteText(e, text);
  return e;
}
// A sequence of strings as yaml-cpp's STL emitter writes one.
ConfigEmitter& operator<<(ConfigEmitter& e, const std::vector<std::string>& texts);

// Writes what a Serialize() visits, every field, in its order; doubles to 17 digits (they read
// back exactly), lists in flow style, enums by name; keys and strings by WriteText.
class YamlWriteArchive {
 public:
  explicit YamlWriteArchive(YAML::Emitter* e) : e_(e) {}
  template <typename T>
  void Visit(const char* key, T* v) {
    *e_ << YAML::Key;
    WriteText(*e_, key);
    *e_ << YAML::Value;
    Put(*v);
  }
  // Every field of `options` at the emitter's current map level.
  template <typename T>
  void Write(const T& options) {
    const_cast<T&>(options).Serialize(this);  // Serialize only reads through a writing archive
  }

 private:
  void Put(double v) { *e_ << v; }
  void Put(int v) { *e_ << v; }
  void Put(long v) { *e_ << v; }
  void Put(std::uint64_t v) { *e_ << v; }
  void Put(bool v) { *e_ << v; }
  void Put(const std::string& v) { WriteText(*e_, v); }
  void Put(const std::vector<double>& v) {
    *e_ << YAML::Flow << YAML::BeginSeq;
    for (double x : v) *e_ << x;
    *e_ << YAML::EndSeq;
  }
  void Put(const std::vector<std::string>& v) {
    *e_ << YAML::Flow << YAML::BeginSeq;
    for (const std::string& x : v) WriteText(*e_, x);
    *e_ << YAML::EndSeq;
  }
  template <typename E, std::enable_if_t<std::is_enum_v<E>, int> = 0>
  void Put(E v) {
    WriteText(*e_, NameOf(v));
  }
  YAML::Emitter* e_;
};

// Converts a scalar node to a double, naming `path` in the error.
double ScalarToDouble(const YAML::Node& node, const std::string& path, const SourceMap& source);

// Lists of sections (reference profiles, brake phases, events, links) longer than this are
// refused before they are read.
inline constexpr std::size_t kMaxListEntries = 1000;

// Where a YAML text comes from. Text this program's emitter wrote from one node (a sweep's
// runs) is one document by construction, so its parse skips the scan that counts documents (a
// second pass over the text: about a million instructions for a config).
enum class YamlOrigin { kUser, kEmitted };

// Parses YAML text; syntax errors become ConfigError with the line. Refused too: a repeated key,
// a second document (not looked for in emitted text), nesting deeper than 64, more than 10^6
// values (aliases expanded).
YAML::Node ParseYaml(const std::string& text, const std::string& file,
                     YamlOrigin origin = YamlOrigin::kUser);
YAML::Node LoadYamlFile(const std::string& file);

}  // namespace passivearm::experiments
