// CSV import: the map, the round trip simulate -> CSV -> import, and every kind of bad input.
#include "passivearm/experiments/io/csv_log.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "passivearm/experiments/experiment.hpp"
#include "passivearm/experiments/io/config_yaml.hpp"
#include "passivearm/experiments/reproduce.hpp"
#include "scratch_directory.hpp"

namespace passivearm::experiments {
namespace {

namespace fs = std::filesystem;

const std::string kData = std::string(PASSIVEARM_SOURCE_DIR) + "/data/lab_arm";

fs::path Work(const std::string& name) {
  static const fs::path dir = passivearm::testing::ScratchDirectory("csv");
  return dir / name;
}

std::string Write(const std::string& name, const std::string& text) {
  const fs::path p = Work(name);
  std::ofstream(p) << text;
  return p.string();
}

// A 2-joint map in SI with a brake on joint 2.
const char* kSimpleMap = R"(time: {column: t}
joints:
  - {position: {column: q1}, torque: {column: tau1}}
  - {type: passive, position: {column: q2}, brake: {column: b2}}
)";

LogData Simulated(const std::string& config, double jitter) {
  LoadedConfig lc = LoadExperimentFile(DefaultConfigsDir() + "/" + config + ".yaml");
  lc.config.sample_jitter = jitter;
  Experiment e(lc.config, lc.source);
  Recording rec;
  EXPECT_EQ(e.Run(rec).status, RunStatus::kOk);
  LogData d;
  d.time = rec.time;
  d.measured_q = rec.measured_q;
  d.measured_qd = rec.measured_qd;
  d.tau = rec.tau;
  d.brake = rec.brake.cast<std::uint8_t>();
  return d;
}

TEST(CsvImport, RoundTripThroughTheLabMapKeepsEverySampleWithinTheCsvPrecision) {
  // Degrees, milliseconds, motor current behind a gear, a reversed encoder, a brake column,
  // jittered timestamps: simulate, write the CSV the lab's way, import, compare.
  const CsvMap map = LoadCsvMap(kData + "/map.yaml");
  const LogData sim = Simulated("excite_realistic", 0.0003);
  std::ostringstream csv;
  const int digits = 9;
  ExportCsv(sim, map, csv, digits);
  const std::string path = Write("round_trip.csv", csv.str());
  const ImportedLog im = ImportCsv({path}, map);
  const LogData& log = im.log;
  ASSERT_EQ(log.time.size(), sim.time.size());
  const double rel = 1.0 * std::pow(10.0, 1 - digits);  // one unit in the last printed digit
  for (Eigen::Index k = 0; k < sim.time.size(); ++k) {
    ASSERT_NEAR(log.time[k], sim.time[k], 1e-3 * rel * std::max(1e-3, sim.time[k]) + 1e-15);
    for (int i = 0; i < 2; ++i) {
      ASSERT_NEAR(log.measured_q(k, i), sim.measured_q(k, i),
                  rel * std::abs(sim.measured_q(k, i)) + 1e-300);
      ASSERT_NEAR(log.tau(k, i), sim.tau(k, i), rel * std::abs(sim.tau(k, i)) + 1e-300);
      ASSERT_EQ(log.brake(k, i), sim.brake(k, i));
    }
  }
  EXPECT_EQ(im.active, (std::vector<bool>{true, false}));
  EXPECT_EQ(im.joint_names, (std::vector<std::string>{"shoulder", "elbow"}));
  // The brake really switches in this log, and the jitter survived.
  EXPECT_GT(log.brake.col(1).cast<int>().sum(), 0);
  EXPECT_LT(log.brake.col(1).cast<int>().sum(), log.time.size());
  EXPECT_GT(std::abs(log.time[1] - 0.002), 1e-6);
}

TEST(CsvImport, UnitsSignsOffsetsGearAndCurrent) {
  const std::string map = Write("units_map.yaml", R"(delimiter: ";"
time: {column: t_ms, unit: ms}
joints:
  - position: {column: a, unit: deg, sign: -1, offset: 0.5}
    velocity: {column: v, unit: deg/s}
    torque: {column: i, unit: A, torque_constant: 0.1, gear_ratio: 50}
    measured_torque: {column: m, unit: mN m}
)");
  const std::string csv =
      Write("units.csv", "# logger v2\nt_ms;a;v;i;m\n0;90;180;2;1500\n2;45;-90;1;750\n");
  const ImportedLog im = ImportCsv({csv}, LoadCsvMap(map));
  EXPECT_DOUBLE_EQ(im.log.time[1], 0.002);
  EXPECT_NEAR(im.log.measured_q(0, 0), -M_PI / 2 + 0.5, 1e-15);
  EXPECT_NEAR((*im.log.measured_qd)(1, 0), -M_PI / 2, 1e-15);
  EXPECT_NEAR(im.log.tau(0, 0), 2 * 0.1 * 50, 1e-12);
  EXPECT_NEAR((*im.log.measured_tau)(1, 0), 0.75, 1e-15);
  // A logger with only a torque sensor: the measured torque stands in for the commanded one.
  const std::string sensor_map = Write("sensor_map.yaml", R"(time: {column: t}
joints:
  - {position: {column: q}, measured_torque: {column: m, unit: mN m}}
)");
  const ImportedLog sensed =
      ImportCsv({Write("sensor.csv", "t,q,m\n0,0,100\n1,0,200\n")}, LoadCsvMap(sensor_map));
  EXPECT_NEAR(sensed.log.tau(1, 0), 0.2, 1e-15);
  EXPECT_NEAR((*sensed.log.measured_tau)(1, 0), 0.2, 1e-15);
}

TEST(CsvImport, OutputRecordsSourcesChecksumsAndMapAndReadsAsALog) {
  const std::string map_path = Write("tiny_map.yaml", R"(time: {column: t}
joints:
  - {position: {column: q1}, torque: {column: tau1}}
)");
  // Its SHA-256 from coreutils' sha256sum.
  const std::string csv = Write("tiny.csv", "t,q1,tau1\n0,0.5,1\n0.002,0.6,1.5\n");
  const CsvMap map = LoadCsvMap(map_path);
  const ImportedLog im = ImportCsv({csv}, map);
  EXPECT_EQ(im.sha256[0], "d5ff3e268802b9b451be4e5a34ddfb5157a1fa8bf11cb9ec25d22fb943a8d616");
  EXPECT_EQ(im.files[0], "tiny.csv");
  const std::string out = Work("tiny.h5").string();
  fs::remove(out);
  WriteImported(out, im, map, false);
  const LogData back = ReadLog(out);
  EXPECT_EQ(back.time.size(), 2);
  EXPECT_DOUBLE_EQ(back.measured_q(1, 0), 0.6);
  EXPECT_DOUBLE_EQ(back.tau(1, 0), 1.5);
  EXPECT_TRUE(HasRootAttribute(out, "source_sha256"));
  EXPECT_TRUE(HasRootAttribute(out, "map"));
  EXPECT_THROW(WriteImported(out, im, map, false), InvalidInput);  // never overwritten silently
}

TEST(CsvImport, SeveralFilesAreOneSegmentEach) {
  const CsvMap map = LoadCsvMap(Write("simple_map.yaml", kSimpleMap));
  const std::string a = Write("part1.csv", "t,q1,tau1,q2,b2\n0,0,1,0,1\n0.002,0,1,0,1\n");
  const std::string b = Write("part2.csv", "q2,b2,t,q1,tau1\n0.1,0,0.004,0.01,2\n");  // other order
  const ImportedLog im = ImportCsv({a, b}, map);
  ASSERT_EQ(im.log.time.size(), 3);
  EXPECT_DOUBLE_EQ(im.log.measured_q(2, 1), 0.1);
  EXPECT_EQ(im.log.brake(2, 1), 0);
  EXPECT_EQ(im.files.size(), 2u);
  EXPECT_EQ(im.log.segment, Eigen::Vector3i(0, 0, 1));
  // A file that restarts its clock (a real session): its own segment, time as recorded.
  const std::string c = Write("part3.csv", "t,q1,tau1,q2,b2\n0,0.5,1,0,1\n0.002,0.5,1,0,1\n");
  const ImportedLog restarted = ImportCsv({a, c}, map);
  EXPECT_EQ(restarted.log.segment, (Eigen::VectorXi(4) << 0, 0, 1, 1).finished());
  EXPECT_DOUBLE_EQ(restarted.log.time[2], 0.0);
  // Within one file time must still increase.
  const std::string d = Write("part4.csv", "t,q1,tau1,q2,b2\n0,0,1,0,1\n0,0,1,0,1\n");
  try {
    ImportCsv({a, d}, map);
    FAIL();
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("part4.csv:3:1"), std::string::npos) << e.what();
  }
  // Written and read back with its segments; export refuses a log of several clocks.
  WriteImported(Work("segments.h5").string(), restarted, map, true);
  const LogData back = ReadLog(Work("segments.h5").string());
  EXPECT_EQ(back.segment, restarted.log.segment);
  std::ostringstream os;
  EXPECT_THROW(ExportCsv(back, map, os), InvalidInput);
}

// Each bad input: the message names file, line and (where there is one) column.
void ExpectError(const std::string& csv_text, const std::string& where, const std::string& what) {
  const CsvMap map = LoadCsvMap(Write("simple_map.yaml", kSimpleMap));
  const std::string path = Write("bad.csv", csv_text);
  try {
    ImportCsv({path}, map);
    FAIL() << "accepted: " << csv_text;
  } catch (const InvalidInput& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("bad.csv:" + where + ":"), std::string::npos) << m;
    EXPECT_NE(m.find(what), std::string::npos) << m;
  }
}

TEST(CsvImport, BadInputNamesFileLineAndColumn) {
  const std::string header = "t,q1,tau1,q2,b2\n";
  ExpectError("t,q1,q2,b2\n0,0,0,0\n", "1", "expected a column 'tau1'");
  ExpectError(header + "0,0,1,0,1\n0.002,abc,1,0,1\n", "3:2", "expected a number, got 'abc'");
  ExpectError(header + "0,0,1,0,1\n0.002,0,nan,0,1\n", "3:3", "expected a finite number");
  ExpectError(header + "0,0,1,0,1\n0.002,0,1,0\n", "3", "expected 5 fields like the header, got 4");
  ExpectError(header + "0,0,1,0,1\n0.004,0,1,0,1\n0.003,0,1,0,1\n", "4:1",
              "expected increasing time");
  ExpectError(header + "0,0,1,0,1\n0,0,1,0,1\n", "3:1", "expected increasing time");
  ExpectError(header + "0,0,1,,1\n", "2:4", "expected a number, got ''");
  ExpectError(header, "1", "expected rows after the header");
}

TEST(CsvImport, BadMapsNameTheLineAndKey) {
  auto expect = [](const std::string& text, const std::string& what) {
    try {
      LoadCsvMap(Write("bad_map.yaml", text));
      FAIL() << text;
    } catch (const InvalidInput& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  expect("time: {column: t}\njoints:\n  - {position: {column: q1}}\n",
         "bad_map.yaml:3: joints[0].torque: expected the commanded torque (or a measured_torque)");
  expect(
      "time: {column: t, unit: hours}\njoints:\n  - {position: {column: q}, torque: {column: u}}\n",
      "time.unit");
  expect("time: {column: t}\njoints:\n  - {position: {column: q}, torque: {column: u, unit: A}}\n",
         "torque_constant");
  expect("time: {column: t}\njoints:\n  - {position: {column: q, sign: 2}, torque: {column: u}}\n",
         "sign");
  expect("time: {column: t}\njoint:\n  - {}\n", "joint");
  expect(
      "time: {column: t}\njoints:\n  - {type: passive, position: {column: q}, torque: {column: "
      "u}}\n",
      "expected no commanded torque on a passive joint");
}

}  // namespace
}  // namespace passivearm::experiments
