#include "passivearm/experiments/io/yaml_archive.hpp"

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <set>
#include <sstream>
#include <string_view>

#include "passivearm/experiments/io/atomic_write.hpp"
#include "yaml-cpp/eventhandler.h"
#include "yaml-cpp/parser.h"

namespace passivearm::experiments {
namespace {

std::string Describe(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Null:
      return "nothing";
    case YAML::NodeType::Scalar: {
      // The offending token only: up to its first blank, at most 40 characters (never a file).
      std::string s = node.Scalar().substr(0, node.Scalar().find_first_of(" \t\n"));
      if (s.size() > 40) s = s.substr(0, 40) + "...";
      return "'" + s + "'";
    }
    case YAML::NodeType::Sequence:
      return "a list";
    case YAML::NodeType::Map:
      return "a map";
    default:
      return "an undefined value";
  }
}

}  // namespace

int SourceMap::LineOf(const std::string& path) const {
  std::string p = path;
  while (true) {
    auto it = lines_.find(p);
    if (it != lines_.end()) return it->second;
    const auto cut = p.find_last_of(".[");
    if (cut == std::string::npos || cut == 0) {
      // A missing top-level key: point at the root map.
      if (p.empty()) return 0;
      p.clear();
      continue;
    }
    p = p.substr(0, cut);
  }
}

std::string SourceMap::Where(const std::string& path) const {
  const int line = LineOf(path);
  std::string w = file_.empty() ? std::string("config") : file_;
  if (line > 0) w += ":" + std::to_string(line);
  return w + ": ";
}

void SourceMap::Fail(const std::string& path, const std::string& message) const {
  throw ConfigError(path,
                    Where(path).substr(0, Where(path).size() - 2) + ": " + path + ": " + message);
}

bool SourceMap::Written(const std::string& path) const {
  // An entry of a list the file writes (path[k]) counts as written.
  std::string p = path;
  while (!Knows(p) && !p.empty() && p.back() == ']') p = p.substr(0, p.rfind('['));
  return Knows(p);
}

YamlMap::YamlMap(const YAML::Node& node, std::string path, SourceMap* source)
    : node_(node), path_(std::move(path)), source_(source) {
  line_ = node.IsDefined() && !node.IsNull() ? node.Mark().line + 1 : 0;
  if (source_ && line_ > 0 && !source_->Knows(path_)) source_->Note(path_, line_);
  if (node.IsDefined() && !node.IsNull() && !node.IsMap()) {
    source_->Fail(path_.empty() ? "config" : path_,
                  "expected a map of keys, got " + Describe(node));
  }
}

std::string YamlMap::PathOf(const std::string& key) const {
  return path_.empty() ? key : path_ + "." + key;
}

bool YamlMap::Has(const std::string& key) const {
  return node_.IsMap() && node_[key].IsDefined() && !node_[key].IsNull();
}

YAML::Node YamlMap::Node(const std::string& key) const {
  used_.insert(key);
  if (!node_.IsMap()) return YAML::Node();
  YAML::Node child = node_[key];
  // A missing key gives yaml-cpp's invalid node, on which most calls throw: use a null node.
  if (!child.IsDefined()) return YAML::Node(YAML::NodeType::Null);
  if (source_) {
    // The key's own line: a block value starts on the next one.
    int line = child.Mark().line + 1;
    for (const auto& kv : node_) {
      if (kv.first.IsScalar() && kv.first.Scalar() == key) line = kv.first.Mark().line + 1;
    }
    source_->Note(PathOf(key), line > 0 ? line : line_);
  }
  return child;
}

void YamlMap::Fail(const std::string& key, const std::string& message) const {
  source_->Fail(PathOf(key), message);
}

double ScalarToDouble(const YAML::Node& node, const std::string& path, const SourceMap& source) {
  if (!node.IsScalar()) source.Fail(path, "expected a number, got " + Describe(node));
  const std::string& s = node.Scalar();
  if (s == ".inf" || s == ".Inf" || s == "+.inf") return INFINITY;
  if (s == "-.inf" || s == "-.Inf") return -INFINITY;
  const char* begin = s.c_str();
  char* end = nullptr;
  const double v = std::strtod(begin, &end);
  if (s.empty() || end == begin || *end != '\0' || std::isnan(v)) {
    source.Fail(path, "expected a number, got '" + s + "'");
  }
  return v;
}

double YamlMap::GetDouble(const std::string& key, double fallback) {
  YAML::Node n = Node(key);
  if (!n.IsDefined() || n.IsNull()) return fallback;
  return ScalarToDouble(n, PathOf(key), *source_);
}

double YamlMap::RequireDouble(const std::string& key) {
  if (!Has(key)) Fail(key, "expected a number, got nothing (the key is required)");
  return GetDouble(key, 0.0);
}

int YamlMap::GetInt(const std::string& key, int fallback) {
  const double v = GetDouble(key, fallback);
  if (v != std::floor(v) || std::abs(v) > 2e9)
    Fail(key, "expected an integer, got " + NumberText(v));
  return static_cast<int>(v);
}

long YamlMap::GetLong(const std::string& key, long fallback) {
  const double v = GetDouble(key, static_cast<double>(fallback));
  if (v != std::floor(v) || std::abs(v) > 9e15)
    Fail(key, "expected an integer, got " + NumberText(v));
  return static_cast<long>(v);
}

std::uint64_t YamlMap::GetUint64(const std::string& key, std::uint64_t fallback) {
  YAML::Node n = Node(key);
  if (!n.IsDefined() || n.IsNull()) return fallback;
  if (!n.IsScalar()) Fail(key, "expected a non-negative integer, got " + Describe(n));
  const std::string& s = n.Scalar();
  if (s.empty() || s.find_first_not_of("0123456789") != std::string::npos || s.size() > 19) {
    Fail(key, "expected a non-negative integer, got '" + s + "'");
  }
  return std::stoull(s);
}

bool YamlMap::GetBool(const std::string& key, bool fallback) {
  YAML::Node n = Node(key);
  if (!n.IsDefined() || n.IsNull()) return fallback;
  if (n.IsScalar()) {
    const std::string& s = n.Scalar();
    if (s == "true") return true;
    if (s == "false") return false;
  }
  Fail(key, "expected true or false, got " + Describe(n));
}

std::string YamlMap::GetString(const std::string& key, const std::string& fallback) {
  YAML::Node n = Node(key);
  if (!n.IsDefined() || n.IsNull()) return fallback;
  if (!n.IsScalar()) Fail(key, "expected a string, got " + Describe(n));
  return n.Scalar();
}

std::string YamlMap::RequireString(const std::string& key) {
  if (!Has(key)) Fail(key, "expected a string, got nothing (the key is required)");
  return GetString(key, "");
}

std::vector<double> YamlMap::GetDoubles(const std::string& key,
                                        const std::vector<double>& fallback) {
  YAML::Node n = Node(key);
  if (!n.IsDefined() || n.IsNull()) return fallback;
  if (n.IsScalar()) return {ScalarToDouble(n, PathOf(key), *source_)};
  if (!n.IsSequence()) Fail(key, "expected a list of numbers, got " + Describe(n));
  std::vector<double> out;
  for (size_t i = 0; i < n.size(); ++i) {
    out.push_back(ScalarToDouble(n[i], PathOf(key) + "[" + std::to_string(i) + "]", *source_));
  }
  return out;
}

std::vector<std::string> YamlMap::GetStrings(const std::string& key,
                                             const std::vector<std::string>& fallback) {
  YAML::Node n = Node(key);
  if (!n.IsDefined() || n.IsNull()) return fallback;
  if (n.IsScalar()) return {n.Scalar()};
  if (!n.IsSequence()) Fail(key, "expected a list of names, got " + Describe(n));
  std::vector<std::string> out;
  for (size_t i = 0; i < n.size(); ++i) {
    if (!n[i].IsScalar()) {
      source_->Fail(PathOf(key) + "[" + std::to_string(i) + "]",
                    "expected a name, got " + Describe(n[i]));
    }
    out.push_back(n[i].Scalar());
  }
  return out;
}

std::string YamlMap::GetChoice(const std::string& key, const std::string& fallback,
                               const std::vector<std::string>& choices) {
  const std::string v = GetString(key, fallback);
  for (const auto& c : choices) {
    if (c == v) return v;
  }
  std::string list;
  for (const auto& c : choices) list += (list.empty() ? "" : ", ") + c;
  Fail(key, "expected one of " + list + ", got '" + v + "'");
}

YamlMap YamlMap::GetMap(const std::string& key) {
  YAML::Node n = Node(key);
  if (n.IsDefined() && !n.IsNull() && !n.IsMap()) Fail(key, "expected a map, got " + Describe(n));
  return YamlMap(n.IsDefined() ? n : YAML::Node(), PathOf(key), source_);
}

std::vector<YamlMap> YamlMap::GetMapList(const std::string& key) {
  YAML::Node n = Node(key);
  std::vector<YamlMap> out;
  if (!n.IsDefined() || n.IsNull()) return out;
  if (!n.IsSequence()) Fail(key, "expected a list, got " + Describe(n));
  if (n.size() > kMaxListEntries) {
    Fail(key, "expected at most " + std::to_string(kMaxListEntries) + " entries, got " +
                  std::to_string(n.size()));
  }
  for (size_t i = 0; i < n.size(); ++i) {
    const std::string p = PathOf(key) + "[" + std::to_string(i) + "]";
    if (!n[i].IsMap()) source_->Fail(p, "expected a map, got " + Describe(n[i]));
    out.emplace_back(n[i], p, source_);
  }
  return out;
}

void YamlMap::Finish() const {
  if (!node_.IsMap()) return;
  for (const auto& kv : node_) {
    const std::string key = kv.first.as<std::string>();
    if (used_.count(key)) continue;
    std::string known;
    for (const auto& k : used_) known += (known.empty() ? "" : ", ") + k;
    if (source_) source_->Note(PathOf(key), kv.first.Mark().line + 1);
    source_->Fail(PathOf(key), "unknown key (expected one of: " + known + ")");
  }
}

namespace {

// A document's shape: no repeated key (yaml-cpp keeps both entries and finds the first), no
// nesting deeper than kMaxDepth, at most kMaxNodes nodes with aliases counted where they are
// used (so an alias bomb is refused instead of walked).
constexpr int kMaxDepth = 64;
constexpr long kMaxNodes = 1000000;

void CheckShape(const YAML::Node& node, const std::string& file, int depth, long& nodes) {
  if (++nodes > kMaxNodes || depth > kMaxDepth) {
    throw ConfigError("yaml", file + ":" + std::to_string(node.Mark().line + 1) +
                                  ": expected at most " + std::to_string(kMaxNodes) +
                                  " values nested at most " + std::to_string(kMaxDepth) +
                                  " deep (aliases expanded), got more");
  }
  if (node.IsSequence()) {
    for (const YAML::Node& item : node) CheckShape(item, file, depth + 1, nodes);
  } else if (node.IsMap()) {
    std::set<std::string> seen;
    for (const auto& kv : node) {
      if (!kv.first.IsScalar()) {
        throw ConfigError("yaml", file + ":" + std::to_string(kv.first.Mark().line + 1) +
                                      ": expected a name as key, got " + Describe(kv.first));
      }
      const std::string key = kv.first.Scalar();
      if (!seen.insert(key).second) {
        throw ConfigError("yaml", file + ":" + std::to_string(kv.first.Mark().line + 1) + ": " +
                                      key + ": expected each key once, got it again");
      }
      CheckShape(kv.second, file, depth + 1, nodes);
    }
  }
}

// Notes, per document, whether it holds anything and where its first event is.
class DocumentScan : public YAML::EventHandler {
 public:
  int documents = 0;
  bool content = false;  // of the last document
  YAML::Mark first;      // of the last document

  void OnDocumentStart(const YAML::Mark&) override {
    ++documents;
    content = false;
    seen_ = false;
  }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& mark, YAML::anchor_t) override { Note(mark, false); }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t) override { Note(mark, true); }
  void OnScalar(const YAML::Mark& mark, const std::string&, YAML::anchor_t,
                const std::string&) override {
    Note(mark, true);
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {
    Note(mark, true);
  }
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {
    Note(mark, true);
  }
  void OnMapEnd() override {}

 private:
  void Note(const YAML::Mark& mark, bool is_content) {
    if (!seen_) first = mark;
    seen_ = true;
    content = content || is_content;
  }
  bool seen_ = false;
};

// The number of documents in `text`, at most 2. yaml-cpp 0.7's LoadAll never returns on a token
// that starts no node (a ',' outside brackets): its parser reports an empty document at the
// same place again and again. Such a repeat is refused as invalid YAML at its line.
int CountDocuments(const std::string& text, const std::string& file) {
  std::istringstream in(text);
  YAML::Parser parser(in);
  DocumentScan scan;
  YAML::Mark previous;
  bool previous_empty = false;
  while (scan.documents < 2 && parser.HandleNextDocument(scan)) {
    if (!scan.content && previous_empty && scan.first.pos == previous.pos) break;
    previous = scan.first;
    previous_empty = !scan.content;
  }
  if (scan.documents == 2 && !scan.content && previous_empty && scan.first.pos == previous.pos) {
    throw ConfigError("yaml", file + ":" + std::to_string(scan.first.line + 1) +
                                  ": not valid YAML: expected a value, got a token that starts "
                                  "none (a ',' outside brackets?)");
  }
  if (scan.documents == 2) {
    throw ConfigError("yaml", file + ":" + std::to_string(scan.first.line + 1) +
                                  ": expected one YAML document, got a second one");
  }
  return scan.documents;
}

}  // namespace

namespace {

// yaml-cpp writes a name plain: its start and every character are allowed in a plain scalar
// (block and flow context alike), and it is not a null ("~", "null", "Null", "NULL").
bool IsPlainName(const char* text, std::size_t size) {
  if (size == 0 || size > 1024) return false;  // yaml-cpp writes longer strings as long keys
  const auto letter = [](char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z'); };
  if (!letter(text[0]) && text[0] != '_') return false;
  for (std::size_t i = 1; i < size; ++i) {
    const char c = text[i];
    if (!letter(c) && !(c >= '0' && c <= '9') && c != '_') return false;
  }
  const std::string_view name(text, size);
  return name != "null" && name != "Null" && name != "NULL";
}

// The text itself, streamed by yaml-cpp's scalar path for integers (no test of the characters,
// the same placement as a plain string's).
struct PlainText {
  const char* text;
  std::size_t size;
};
std::ostream& operator<<(std::ostream& os, PlainText t) { return os.write(t.text, t.size); }

void WriteText(YAML::Emitter& e, const char* text, std::size_t size) {
  if (IsPlainName(text, size)) {
    e.WriteIntegralType(PlainText{text, size});
  } else {
    e << std::string(text, size);
  }
}

}  // namespace

void WriteText(YAML::Emitter& e, const std::string& text) {
  WriteText(e, text.data(), text.size());
}
void WriteText(YAML::Emitter& e, const char* text) { WriteText(e, text, std::strlen(text)); }

ConfigEmitter& operator<<(ConfigEmitter& e, const std::vector<std::string>& texts) {
  e << YAML::BeginSeq;
  for (const std::string& t : texts) WriteText(e, t);
  e << YAML::EndSeq;
  return e;
}

YAML::Node ParseYaml(const std::string& text, const std::string& file, YamlOrigin origin) {
  YAML::Node root;
  try {
    if (origin == YamlOrigin::kEmitted || CountDocuments(text, file) == 1) root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ConfigError("yaml",
                      file + ":" + std::to_string(e.mark.line + 1) + ": not valid YAML: " + e.msg);
  }
  long nodes = 0;
  CheckShape(root, file, 0, nodes);
  return root;
}

YAML::Node LoadYamlFile(const std::string& file) {
  std::string text;
  try {
    text = ReadTextFile(file, "file", kMaxConfigBytes);
  } catch (const InvalidInput& e) {
    throw ConfigError("file", e.message());
  }
  return ParseYaml(text, file);
}

}  // namespace passivearm::experiments
