// Configs: the malformed corpus (each rejected with the key and its line, and no output file),
// and the resolved config's round trip.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "passivearm/experiments/config_yaml.hpp"
#include "passivearm/experiments/reproduce.hpp"
#include "passivearm/experiments/runner.hpp"

namespace passivearm::experiments {
namespace {

namespace fs = std::filesystem;

std::string ReadText(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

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
    const fs::path out =
        fs::temp_directory_path() / ("passivearm_bad_" + entry.path().stem().string());
    fs::remove_all(out);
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

TEST(Config, ResolvedConfigRoundTrips) {
  for (const std::string& name : PaperSet()) {
    const LoadedConfig a = LoadExperimentFile(DefaultConfigsDir() + "/" + name + ".yaml");
    const std::string emitted = EmitExperiment(a.config);
    const LoadedConfig b = LoadExperimentText(emitted, name + " (resolved)", "");
    EXPECT_EQ(EmitExperiment(b.config), emitted) << name;
  }
}

TEST(Config, DefaultsAreFilledIn) {
  const LoadedConfig a = LoadExperimentFile(DefaultConfigsDir() + "/fig5a_ideal.yaml");
  EXPECT_EQ(a.config.plant.integrator, "cvode_adams");
  EXPECT_DOUBLE_EQ(a.config.sample_time, 0.002);
  EXPECT_EQ(a.config.controller.controlled, std::vector<std::string>{"y"});
  EXPECT_EQ(a.config.robot.chain.links.size(), 2u);
}

}  // namespace
}  // namespace passivearm::experiments
