// Configs: the malformed corpus (each rejected with the key and its line, and no output file),
// and the resolved config's round trip.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "passivearm/experiments/io/config_yaml.hpp"
#include "passivearm/experiments/io/yaml_archive.hpp"
#include "passivearm/experiments/reproduce.hpp"
#include "passivearm/experiments/runner.hpp"
#include "read_text.hpp"
#include "scratch_directory.hpp"

namespace passivearm::experiments {
namespace {

namespace fs = std::filesystem;

using passivearm::testing::ReadText;

TEST(BadConfigs, EachIsRejectedWithKeyAndLineAndNoOutput) {
  const fs::path dir = fs::path(PASSIVEARM_TEST_DATA) / "bad_configs";
  int count = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().extension() != ".yaml") continue;
    ++count;
    const std::string text = ReadText(entry.path());
    const std::string expect = text.substr(10, text.find('\n') - 10);
    int marked_line = 0, line = 0;
    std::istringstream lines(text);
    for (std::string l; std::getline(lines, l);) {
      ++line;
      if (l.find("#<<") != std::string::npos) marked_line = line;
    }
    const fs::path out = passivearm::testing::ScratchPath("bad_" + entry.path().stem().string());
    RunOptions o;
    o.output_dir = out.string();
    try {
      RunExperimentFile(entry.path().string(), o);
      ADD_FAILURE() << entry.path() << " was accepted";
    } catch (const InvalidInput& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find(expect), std::string::npos) << entry.path().filename() << ": " << msg;
      if (marked_line > 0) {
        EXPECT_NE(msg.find(":" + std::to_string(marked_line) + ":"), std::string::npos)
            << entry.path().filename() << " (line " << marked_line << "): " << msg;
      } else {
        EXPECT_TRUE(std::regex_search(msg, std::regex(":[0-9]+: "))) << msg;
      }
    }
    EXPECT_FALSE(fs::exists(out) && !fs::is_empty(out)) << entry.path();
  }
  EXPECT_GE(count, 20);
}

// The message is the whole story once: where, which key, what was expected and the value as
// written (not std::to_string's six decimals), with the key not repeated in front of the file.
TEST(BadConfigs, TheMessageSaysFileLineKeyAndValueOnce) {
  const std::string file = std::string(PASSIVEARM_TEST_DATA) + "/bad_configs/11_negative_pole.yaml";
  try {
    LoadExperimentFile(file);
    FAIL() << "accepted";
  } catch (const InvalidInput& e) {
    EXPECT_EQ(std::string(e.what()),
              file + ":7: controller.pole: expected a finite value > 0, got -1");
    EXPECT_EQ(e.field(), "controller.pole");
  }
  try {
    std::string text = ReadText(DefaultConfigsDir() + "/fig5a_ideal.yaml");
    const std::string duration = "duration: 3.0";
    ASSERT_NE(text.find(duration), std::string::npos);
    text.replace(text.find(duration), duration.size(), "duration: 2.5e-7");
    LoadExperimentText(text, "t.yaml", "");
    FAIL() << "accepted";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("got 2.5e-07"), std::string::npos) << e.what();
  }
}

TEST(Config, ResolvedConfigRoundTrips) {
  for (const auto& entry : fs::directory_iterator(DefaultConfigsDir())) {
    if (entry.path().extension() != ".yaml") continue;
    const std::string name = entry.path().stem().string();
    const LoadedConfig a = LoadExperimentFile(entry.path().string());
    const std::string emitted = EmitExperiment(a.config);
    const LoadedConfig b = LoadExperimentText(emitted, name + " (resolved)", "");
    EXPECT_EQ(EmitExperiment(b.config), emitted) << name;
  }
}

// Emitted text (a sweep's runs) skips the scan for a second document and nothing else: every
// shipped config's resolved text reads to the same config with the same key lines, and a
// repeated key is still refused at its line. A user's text keeps the scan.
TEST(Config, EmittedTextReadsAsUserText) {
  for (const auto& entry : fs::directory_iterator(DefaultConfigsDir())) {
    if (entry.path().extension() != ".yaml") continue;
    const std::string name = entry.path().stem().string();
    const std::string emitted = EmitExperiment(LoadExperimentFile(entry.path().string()).config);
    const LoadedConfig user = LoadExperimentText(emitted, name, "");
    const LoadedConfig ours = LoadExperimentText(emitted, name, "", YamlOrigin::kEmitted);
    EXPECT_EQ(EmitExperiment(ours.config), emitted) << name;
    for (const char* key : {"name", "duration", "controller.pole", "plant.rtol", "sensors"})
      EXPECT_EQ(ours.source.LineOf(key), user.source.LineOf(key)) << name << " " << key;
  }
  const std::string text = ReadText(DefaultConfigsDir() + "/fig5a_ideal.yaml");
  const std::string emitted = EmitExperiment(LoadExperimentText(text, "t.yaml", "").config);
  const int lines = static_cast<int>(std::count(emitted.begin(), emitted.end(), '\n'));
  try {
    LoadExperimentText(emitted + "duration: 2\n", "run", "", YamlOrigin::kEmitted);
    FAIL() << "a repeated key was accepted";
  } catch (const InvalidInput& e) {
    EXPECT_EQ(std::string(e.what()), "run:" + std::to_string(lines + 1) +
                                         ": duration: expected each key once, got it again");
  }
  EXPECT_THROW(LoadExperimentText(emitted + "---\nname: second\n", "run", ""), InvalidInput);
  EXPECT_NO_THROW(
      LoadExperimentText(emitted + "---\nname: second\n", "run", "", YamlOrigin::kEmitted));
}

// Sets every field a Serialize() visits to a value other than its default that still passes
// validation: numbers scaled and shifted (infinity becomes finite), booleans flipped, lists
// given one entry, enums the last name of their table.
class Perturb {
 public:
  template <typename T>
  void Visit(const char* key, T* v) {
    keys.push_back(key);
    Change(v);
  }
  std::vector<std::string> keys;

 private:
  static void Change(double* v) { *v = std::isinf(*v) ? 123.0 : *v * 1.25 + 0.001; }
  static void Change(long* v) { *v = *v * 5 / 4 + 1; }
  static void Change(bool* v) { *v = !*v; }
  static void Change(std::vector<double>* v) { *v = {v->empty() ? 0.75 : v->front() * 1.25}; }
  static void Change(std::vector<std::string>* v) { *v = {"q1"}; }
  template <typename E, std::enable_if_t<std::is_enum_v<E>, int> = 0>
  static void Change(E* v) {
    *v = EnumNames(*v).back().value;
  }
};

// WriteText and ConfigEmitter against yaml-cpp's own `e << text`, for names written plain
// without the test and strings that take it, as keys and values in block and flow maps and in
// flow sequences. The resolved config differs from yaml-cpp's only in how strings are written,
// so this is its text, string by string.
TEST(Config, WriteTextWritesWhatYamlCppWrites) {
  const std::vector<std::string> texts = {"a",
                                          "_",
                                          "q1",
                                          "fig5a_ideal",
                                          "Operational",
                                          "y",
                                          "n",
                                          "yes",
                                          "No",
                                          "true",
                                          "False",
                                          "on",
                                          "off",
                                          "null",
                                          "Null",
                                          "NULL",
                                          "nULL",
                                          "inf",
                                          "nan",
                                          "1a",
                                          "a b",
                                          "a:b",
                                          "a: b",
                                          "-x",
                                          "~",
                                          "",
                                          "x#y",
                                          "'q'",
                                          "[x]",
                                          "a,b",
                                          std::string(1024, 'k'),
                                          std::string(1025, 'k'),
                                          "caf\xc3\xa9",
                                          "tab\tin",
                                          "line\nbreak",
                                          ".inf",
                                          "../model.yaml"};
  for (const std::string& t : texts) {
    auto write = [&](auto e, auto&& put) {
      e << YAML::BeginMap << YAML::Key;
      put(e);
      e << YAML::Value;
      put(e);
      e << YAML::Key << "flow" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key;
      put(e);
      e << YAML::Value;
      put(e);
      e << YAML::EndMap << YAML::Key << "seq" << YAML::Value << YAML::Flow << YAML::BeginSeq;
      put(e);
      put(e);
      e << YAML::EndSeq << YAML::Key << "list" << YAML::Value << YAML::Flow
        << std::vector<std::string>{t, t} << YAML::EndMap;
      return std::string(e.c_str());
    };
    const std::string theirs = write(YAML::Emitter(), [&](YAML::Emitter& e) { e << t; });
    EXPECT_EQ(write(YAML::Emitter(), [&](YAML::Emitter& e) { WriteText(e, t); }), theirs) << t;
    EXPECT_EQ(write(ConfigEmitter(), [&](ConfigEmitter& e) { e << t; }), theirs) << t;
    EXPECT_EQ(write(ConfigEmitter(), [&](ConfigEmitter& e) { e << t.c_str(); }), theirs) << t;
  }
}

// Every visited field as text, by key, for comparing two configs field by field.
class Collect {
 public:
  template <typename T>
  void Visit(const char* key, T* v) {
    YAML::Emitter e;
    e.SetDoublePrecision(17);
    YamlWriteArchive(&e).Visit(key, v);
    fields[key] = e.c_str();
  }
  std::map<std::string, std::string> fields;
};

template <typename T>
std::map<std::string, std::string> Fields(const T& options) {
  Collect c;
  const_cast<T&>(options).Serialize(&c);
  return c.fields;
}

// load(emit(c)) == c and emit(load(text)) == text with every field of the Options sections at
// a non-default value: a field the emitter forgot or the reader ignored shows up here.
TEST(Config, EveryOptionsFieldSurvivesEmitAndLoad) {
  for (const char* name : {"fig6_ideal", "excite_ideal"}) {
    LoadedConfig base = LoadExperimentFile(DefaultConfigsDir() + "/" + name + ".yaml");
    ExperimentConfig& c = base.config;
    Perturb p;
    c.plant.options.Serialize(&p);
    c.controller.feedback.Serialize(&p);
    c.controller.feedback.kp = c.controller.feedback.kv = c.controller.feedback.ki = {30.0};
    c.controller.feedback.torque_limit = {2.0};
    if (c.controller.type == "operational") c.controller.guard.Serialize(&p);
    if (c.controller.type == "excitation") c.controller.excitation.Serialize(&p);
    c.sensors.Serialize(&p);
    c.sensors.encoder_counts = {100000.0};
    c.actuator.options.Serialize(&p);
    c.actuator.options.torque_limit = {5.0};
    c.actuator.delay = !c.actuator.delay;
    c.metrics.Serialize(&p);
    c.sample_time = 0.001;
    c.sample_jitter = 1e-4;
    c.duration = 0.5;
    c.seed = 7;
    EXPECT_GE(p.keys.size(), 25u) << name;

    const std::string emitted = EmitExperiment(c);
    const LoadedConfig back = LoadExperimentText(emitted, std::string(name) + " (emitted)", "");
    EXPECT_EQ(EmitExperiment(back.config), emitted) << name;
    EXPECT_EQ(Fields(back.config.plant.options), Fields(c.plant.options));
    EXPECT_NE(Fields(back.config.plant.options), Fields(PlantOptions{}));
    EXPECT_EQ(Fields(back.config.controller.feedback), Fields(c.controller.feedback));
    EXPECT_EQ(Fields(back.config.controller.guard), Fields(c.controller.guard));
    EXPECT_EQ(Fields(back.config.controller.excitation), Fields(c.controller.excitation));
    EXPECT_EQ(Fields(back.config.sensors), Fields(c.sensors));
    EXPECT_NE(Fields(back.config.sensors), Fields(SensorOptions{}));
    EXPECT_EQ(Fields(back.config.actuator.options), Fields(c.actuator.options));
    EXPECT_EQ(back.config.actuator.delay, c.actuator.delay);
    EXPECT_EQ(Fields(back.config.metrics), Fields(c.metrics));
    EXPECT_EQ(back.config.sample_time, 0.001);
    EXPECT_EQ(back.config.sample_jitter, 1e-4);
    EXPECT_EQ(back.config.seed, 7u);
    // Every perturbed field differs from its default, so the comparisons above can fail.
    const auto defaults = Fields(PlantOptions{});
    for (const auto& [key, text] : Fields(back.config.plant.options))
      EXPECT_NE(text, defaults.at(key)) << key;
  }
}

TEST(Config, DefaultsAreFilledIn) {
  const LoadedConfig a = LoadExperimentFile(DefaultConfigsDir() + "/fig5a_ideal.yaml");
  EXPECT_EQ(a.config.plant.options.integrator.method, IntegratorMethod::kCvodeAdams);
  EXPECT_DOUBLE_EQ(a.config.sample_time, 0.002);
  EXPECT_EQ(a.config.controller.controlled, std::vector<std::string>{"y"});
  EXPECT_EQ(a.config.robot.chain.links.size(), 2u);
}

}  // namespace
}  // namespace passivearm::experiments
