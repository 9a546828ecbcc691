// Sweeps: expansion, reproducible draws, resume, parallel = serial, failures recorded; tables.
#include "passivearm/experiments/sweep.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <utility>

#include "passivearm/experiments/io/result_file.hpp"
#include "passivearm/experiments/reproduce.hpp"
#include "passivearm/experiments/table.hpp"
#include "passivearm/model/error.hpp"
#include "scratch_directory.hpp"

namespace passivearm::experiments {
namespace {

namespace fs = std::filesystem;

fs::path Work(const std::string& name) {
  return passivearm::testing::ScratchDirectory("sweep_" + name);
}

std::string WriteSweep(const fs::path& dir, const std::string& body) {
  const std::string path = (dir / "sweep.yaml").string();
  std::ofstream(path) << "base: " << DefaultConfigsDir() << "/fig5a_ideal.yaml\n" << body;
  return path;
}

std::string Read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// summary.csv without the wall-time and resumed columns (which differ between equal runs).
std::string Comparable(const fs::path& csv) {
  std::istringstream in(Read(csv));
  std::string out;
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
    for (size_t i = 0; i < cells.size(); ++i) {
      if (i != 5 && i != 6) out += cells[i] + ",";
    }
    out += "\n";
  }
  return out;
}

const char* kGrid = R"(name: grid
axes:
  - {key: plant.tip_mass, values: [0.0, 0.25, 0.5], labels: [none, quarter, half]}
  - {key: controller.pole, values: [8, 12]}
  - name: sensors
    options:
      - {label: ideal}
      - {label: coarse, set: {sensors.encoder_counts: [4000, 4000], sensors.velocity: filtered_difference}}
  - {key: duration, values: [0.3]}
)";

TEST(Sweep, GridExpansionCrossesEveryAxis) {
  const fs::path dir = Work("grid");
  const SweepSpec spec = LoadSweepFile(WriteSweep(dir, kGrid));
  const std::vector<SweepRun> runs = ExpandSweep(spec);
  ASSERT_EQ(runs.size(), 3u * 2u * 2u);
  // The first axis varies slowest.
  EXPECT_EQ(runs[0].labels, (std::vector<std::string>{"none", "8", "ideal", "0.3"}));
  EXPECT_EQ(runs[1].labels, (std::vector<std::string>{"none", "8", "coarse", "0.3"}));
  EXPECT_EQ(runs[11].labels, (std::vector<std::string>{"half", "12", "coarse", "0.3"}));
  EXPECT_EQ(runs[11].values[0], 0.5);
  EXPECT_EQ(runs[11].name, "grid_11");
  EXPECT_NE(runs[1].config.find("filtered_difference"), std::string::npos);
  EXPECT_NE(runs[11].config.find("tip_mass: 0.5"), std::string::npos);
}

TEST(Sweep, RandomDrawsAreReproducibleAndSeeded) {
  const fs::path dir = Work("random");
  const std::string body = R"(name: mc
samples: 50
seed: 3
axes:
  - {key: plant.scale.mass2, uniform: [0.8, 1.2]}
  - {key: plant.tip_mass, normal: [0.5, 0.1]}
  - {key: "sensors.encoder_counts[1]", choice: [1000, 10000]}
)";
  const SweepSpec spec = LoadSweepFile(WriteSweep(dir, body));
  const std::vector<SweepRun> a = ExpandSweep(spec), b = ExpandSweep(spec);
  ASSERT_EQ(a.size(), 50u);
  double lo = 1e9, hi = -1e9, mean = 0;
  int coarse = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].config, b[i].config);  // same spec, same runs
    lo = std::min(lo, a[i].values[0]);
    hi = std::max(hi, a[i].values[0]);
    mean += a[i].values[1] / a.size();
    coarse += a[i].values[2] == 1000;
    // Each sample runs with its own seed.
    EXPECT_NE(a[i].config.find("seed: " + std::to_string(1 + i)), std::string::npos);
  }
  EXPECT_GE(lo, 0.8);
  EXPECT_LE(hi, 1.2);
  EXPECT_GT(hi - lo, 0.2);
  EXPECT_NEAR(mean, 0.5, 0.05);
  EXPECT_GT(coarse, 10);
  EXPECT_LT(coarse, 40);
  // Another seed, other draws.
  std::string other = body;
  other.replace(other.find("seed: 3"), 7, "seed: 4");
  const std::vector<SweepRun> c = ExpandSweep(LoadSweepFile(WriteSweep(dir, other)));
  EXPECT_NE(c[0].values[0], a[0].values[0]);
}

TEST(Sweep, ParallelEqualsSerialAndResumeSkipsCurrentFiles) {
  const fs::path dir = Work("parallel");
  const SweepSpec spec = LoadSweepFile(WriteSweep(dir, kGrid));
  const std::vector<SweepRun> runs = ExpandSweep(spec);
  SweepOptions serial, parallel;
  serial.jobs = 1;
  serial.output_dir = (dir / "serial").string();
  parallel = serial;
  parallel.jobs = 2;
  parallel.output_dir = (dir / "parallel").string();
  const SweepSummary s1 = RunSweep(spec, runs, serial);
  const SweepSummary s2 = RunSweep(spec, runs, parallel);
  EXPECT_EQ(s1.failures, 0);
  EXPECT_EQ(Comparable(dir / "serial" / "summary.csv"),
            Comparable(dir / "parallel" / "summary.csv"));
  for (const SweepRun& r : runs) {
    EXPECT_EQ(Read(dir / "serial" / (r.name + ".h5")), Read(dir / "parallel" / (r.name + ".h5")))
        << r.name;  // byte for byte
  }
  // Resume: everything current is skipped.
  const SweepSummary again = RunSweep(spec, runs, parallel);
  EXPECT_EQ(again.skipped, static_cast<int>(runs.size()));
  EXPECT_EQ(Comparable(dir / "parallel" / "summary.csv"),
            Comparable(dir / "serial" / "summary.csv"));
  // A stale file (another run's result under this name: its config hash differs) is run again,
  // the rest skipped.
  fs::copy_file(dir / "parallel" / (runs[0].name + ".h5"),
                dir / "parallel" / (runs[3].name + ".h5"), fs::copy_options::overwrite_existing);
  const SweepSummary stale = RunSweep(spec, runs, parallel);
  EXPECT_EQ(stale.skipped, static_cast<int>(runs.size()) - 1);
  EXPECT_FALSE(stale.rows[3].skipped);
  EXPECT_EQ(Read(dir / "parallel" / (runs[3].name + ".h5")),
            Read(dir / "serial" / (runs[3].name + ".h5")));
}

TEST(Sweep, AFailedRunIsRecordedAndTheOthersRun) {
  const fs::path dir = Work("failures");
  const SweepSpec spec = LoadSweepFile(WriteSweep(dir, R"(name: fails
axes:
  - {key: controller.pole, values: [10, -1, 12]}
  - {key: duration, values: [0.2]}
)"));
  SweepOptions o;
  o.output_dir = (dir / "out").string();
  const SweepSummary s = RunSweep(spec, ExpandSweep(spec), o);
  ASSERT_EQ(s.rows.size(), 3u);
  EXPECT_EQ(s.failures, 1);
  EXPECT_EQ(s.rows[1].status, "invalid config");
  EXPECT_NE(s.rows[1].message.find("controller.pole"), std::string::npos) << s.rows[1].message;
  EXPECT_EQ(s.rows[0].status, "ok");
  EXPECT_EQ(s.rows[2].status, "ok");
  EXPECT_FALSE(fs::exists(dir / "out" / "fails_1.h5"));
  EXPECT_NE(Read(dir / "out" / "summary.csv").find("invalid config"), std::string::npos);
  EXPECT_TRUE(fs::exists(dir / "out" / "summary.h5"));
}

// The check before a sweep runs on threads; the error it throws is still the first bad run's,
// whatever thread finds which: runs 3 and 7 are bad, with different fields.
TEST(Sweep, TheCheckOnThreadsNamesTheFirstBadRun) {
  const fs::path dir = Work("check");
  const SweepSpec spec = LoadSweepFile(WriteSweep(dir, R"(name: check
axes:
  - {key: controller.pole, values: [10, 11, 12, -1, 13, 14, 15, 16, 17, 18]}
  - {key: duration, values: [0.2]}
)"));
  std::vector<SweepRun> runs = ExpandSweep(spec);
  ASSERT_EQ(runs.size(), 10u);
  // Run 7's sample time is bad: a field other than run 3's.
  runs[7].config += "\nsample_time: -0.002\n";
  for (int jobs : {1, 2, 4}) {
    try {
      CheckSweepRuns(spec, runs, false, jobs);
      FAIL() << "jobs " << jobs;
    } catch (const InvalidInput& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("(run " + runs[3].name + ")"), std::string::npos) << jobs << ": " << what;
      EXPECT_NE(what.find("controller.pole"), std::string::npos) << jobs << ": " << what;
    }
  }
  runs[3] = ExpandSweep(spec)[0];
  try {
    CheckSweepRuns(spec, runs, false, 2);
    FAIL();
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("sample_time"), std::string::npos) << e.what();
  }
  runs[7] = ExpandSweep(spec)[0];
  EXPECT_NO_THROW(CheckSweepRuns(spec, runs, false, 2));
}

TEST(Sweep, BadSweepFilesNameTheKey) {
  const fs::path dir = Work("bad");
  auto expect = [&](const std::string& body, const std::string& what) {
    try {
      LoadSweepFile(WriteSweep(dir, body));
      FAIL() << body;
    } catch (const InvalidInput& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  expect("name: x\naxes:\n  - {key: a.b, uniform: [2, 1]}\n", "uniform");
  expect("name: x\naxes:\n  - {key: a, values: [1], labels: [p, q]}\n", "labels");
  expect("name: x\naxes:\n  - {values: [1]}\n", "key");
  expect("name: x\nsamples: 0\n", "samples");
  expect("name: 'a b'\n", "name");
  expect("name: x\naxes:\n  - {key: a, values: [1], extra: 2}\n", "extra");
  // A base whose file name is longer than the file system allows (found by fuzz_sweep): refused
  // by key, not a filesystem_error.
  {
    const std::string path = (dir / "long_base.yaml").string();
    std::ofstream(path) << "name: x\nbase: " << std::string(300, 'b') << ".yaml\n";
    try {
      LoadSweepFile(path);
      FAIL() << "a 300-character base";
    } catch (const InvalidInput& e) {
      EXPECT_NE(std::string(e.what()).find("base"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("refuses"), std::string::npos) << e.what();
    }
  }
  // A paper value's `where` text that is not YAML (found by fuzz_sweep: control characters;
  // "[1" the same) matches no run: refused by key, not a YAML parser exception.
  for (const std::string& wanted : {std::string("\"0.\\x0f0\""), std::string("'[1'")}) {
    try {
      ExpandSweep(LoadSweepFile(
          WriteSweep(dir,
                     "name: x\naxes:\n  - {key: plant.tip_mass, values: [0.0, 0.5]}\npaper:\n"
                     "  - {where: {plant.tip_mass: " +
                         wanted + "}, metric: m, value: 1}\n")));
      FAIL() << wanted;
    } catch (const InvalidInput& e) {
      EXPECT_NE(std::string(e.what()).find("paper[0].where"), std::string::npos) << e.what();
    }
  }
}

// The summary's CSV, byte for byte: columns in their documented order (axes, values, paper
// values, metrics as the sorted union), quoting of commas and quotes, empty cells for what a
// run does not have, and no temporary file left behind.
TEST(Sweep, SummaryFilesHaveTheDocumentedColumns) {
  const fs::path dir = Work("summary");
  SweepSummary s;
  s.axis_names = {"plant.tip_mass", "noise"};
  s.axis_random = {false, true};
  SweepRowResult a;
  a.run.index = 0;
  a.run.name = "r0";
  a.run.labels = {"0.5", "0.01"};
  a.run.values = {0.5, 0.01};
  a.run.paper = {{"rms_tracking_error[y]", 0.14}};
  a.status = "ok";
  a.metrics = {{"rms_tracking_error[y]", 0.25}, {"settling_time[y]", 1.5}};
  a.wall_seconds = 2.0;
  SweepRowResult b = a;
  b.run.index = 1;
  b.run.name = "r1";
  b.run.sample = 1;
  b.run.values = {NAN, 0.02};
  b.run.labels = {"light", "0.02"};
  b.run.paper.clear();
  b.status = "dynamic singularity";
  b.message = "stopped at t = 1, \"early\"";
  b.metrics = {{"max_abs_torque[q1]", 3.0}};
  b.skipped = true;
  s.rows = {a, b};
  WriteSweepSummary(dir.string(), s);
  std::ifstream in(dir / "summary.csv");
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_EQ(
      text.str(),
      "index,name,status,message,sample,skipped,wall_seconds,axis:plant.tip_mass,draw:noise,"
      "value:plant.tip_mass,value:noise,paper:rms_tracking_error[y],max_abs_torque[q1],"
      "rms_tracking_error[y],settling_time[y]\n"
      "0,r0,ok,,0,0,2,0.5,0.01,0.5,0.01,0.14,,0.25,1.5\n"
      "1,r1,dynamic singularity,\"stopped at t = 1, \"\"early\"\"\",1,1,2,light,0.02,,0.02,,3,,"
      "\n");
  EXPECT_TRUE(fs::exists(dir / "summary.h5"));
  for (const auto& e : fs::directory_iterator(dir))
    EXPECT_EQ(e.path().string().find(".tmp"), std::string::npos) << e.path();
  EXPECT_EQ(ReadRootAttribute((dir / "summary.h5").string(), "schema"), "passivearm-sweep/1");
}

// docs/sweeps.md's advice for fast realistic sweeps: with rk4 at 0.1 ms in place of the default
// CVODE, 100 paired runs of the realistic Monte Carlo keep their mean steady-state and rms
// errors within 1% of the default's (measured: 0.37% and 0.0002%; at 1 ms the first is 2.7% off).
TEST(Sweep, Rk4AtATenthOfAMillisecondKeepsARealisticTablesMeans) {
  const fs::path dir = Work("integrator");
  const std::string axes = std::string("base: ") + DefaultConfigsDir() +
                           "/fig5a_realistic.yaml\nsamples: 100\naxes:\n"
                           "  - {key: plant.scale.mass2, uniform: [0.8, 1.2]}\n";
  std::ofstream(dir / "cvode.yaml") << "name: cvode\n" << axes;
  std::ofstream(dir / "rk4.yaml") << "name: rk4\n"
                                  << axes
                                  << "  - {name: plant, options: [{label: rk4, set: "
                                     "{plant.integrator: rk4, plant.fixed_step: 0.0001}}]}\n";
  auto means = [&](const std::string& name) {
    const SweepSpec spec = LoadSweepFile((dir / (name + ".yaml")).string());
    SweepOptions o;
    o.output_dir = (dir / name).string();
    const SweepSummary s = RunSweep(spec, ExpandSweep(spec), o);
    EXPECT_EQ(s.failures, 0);
    double sse = 0.0, rms = 0.0;
    for (const SweepRowResult& row : s.rows) {
      sse += row.metrics.at("steady_state_error_true[y]");
      rms += row.metrics.at("rms_tracking_error[y]");
    }
    return std::make_pair(sse / s.rows.size(), rms / s.rows.size());
  };
  const auto [cvode_sse, cvode_rms] = means("cvode");
  const auto [rk4_sse, rk4_rms] = means("rk4");
  EXPECT_NEAR(rk4_sse, cvode_sse, 0.01 * cvode_sse);
  EXPECT_NEAR(rk4_rms, cvode_rms, 0.01 * cvode_rms);
}

TEST(Table, AggregatesKnownInputs) {
  // Two scenarios x two variants, three Monte Carlo runs each, with known values; one failure.
  const fs::path dir = Work("table");
  std::ofstream(dir / "summary.csv")
      << "index,name,status,message,sample,skipped,wall_seconds,axis:scenario,axis:model,"
         "draw:noise,value:scenario,value:model,value:noise,paper:rms_tracking_error[y],"
         "rms_tracking_error[y]\n"
      << "0,r0,ok,,0,0,1,nominal,fixed,0.1,0,0,0.1,0.14,1\n"
      << "1,r1,ok,,1,0,1,nominal,fixed,0.2,0,0,0.2,0.14,2\n"
      << "2,r2,ok,,2,0,1,nominal,fixed,0.3,0,0,0.3,0.14,3\n"
      << "3,r3,ok,,0,0,1,nominal,adaptive,0.1,0,1,0.1,0.14,10\n"
      << "4,r4,ok,,1,0,1,nominal,adaptive,0.2,0,1,0.2,0.14,10\n"
      << "5,r5,dynamic singularity,\"stopped, at 1 s\",2,0,1,nominal,adaptive,0.3,0,1,0.3,0.14,\n"
      << "6,r6,ok,,0,0,1,load,fixed,0.1,1,0,0.1,,4\n"
      << "7,r7,ok,,0,0,1,load,adaptive,0.1,1,1,0.1,,5\n";
  TableOptions o;
  o.by = {"scenario"};
  o.metrics = {"rms_tracking_error"};
  const std::string md = RobustnessTable({ReadSummaryCsv(dir.string())}, o);
  // nominal/fixed: mean 2, sample std 1; nominal/adaptive: 10 ± 0 with one failure.
  EXPECT_NE(md.find("| nominal | rms_tracking_error[y] = 0.14 | 2 ± 1 | 10 ± 0 (1 failed) | 6 (3 "
                    "per column) (1 failed) |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| load | - | 4 | 5 | 2 (1 per column) |"), std::string::npos) << md;
  o.format = "csv";
  const std::string csv = RobustnessTable({ReadSummaryCsv((dir / "summary.csv").string())}, o);
  EXPECT_NE(csv.find("nominal,rms_tracking_error[y] = 0.14,2 +- 1,10 +- 0 (1 failed),6 (1 failed)"),
            std::string::npos)
      << csv;
  o.by = {"nope"};
  EXPECT_THROW(RobustnessTable({ReadSummaryCsv(dir.string())}, o), InvalidInput);
  // Steps with different controlled coordinates (y in one, x in the other) merge into one
  // column per metric prefix.
  std::ofstream(dir / "steps.csv") << "index,name,status,message,sample,skipped,wall_seconds,"
                                      "axis:step,rms_tracking_error[x],rms_tracking_error[y]\n"
                                   << "0,a,ok,,0,0,1,5a,,1\n1,b,ok,,0,0,1,5a,,3\n"
                                   << "2,c,ok,,0,0,1,5b,7,\n";
  TableOptions merged;
  merged.metrics = {"rms_tracking_error"};
  const std::string steps = RobustnessTable({ReadSummaryCsv((dir / "steps.csv").string())}, merged);
  EXPECT_NE(steps.find("| step | rms_tracking_error | runs |"), std::string::npos) << steps;
  EXPECT_NE(steps.find("| 5a | 2 ± 1.4 | 2 |"), std::string::npos) << steps;
  EXPECT_NE(steps.find("| 5b | 7 | 1 |"), std::string::npos) << steps;
  // --units mm: x and y errors and the paper's value in mm (the values above are in m: 1 m is
  // 1000 mm), the unit in the column's name; angles and torques stay SI.
  std::ofstream(dir / "units.csv")
      << "index,name,status,message,sample,skipped,wall_seconds,axis:step,paper:"
         "steady_state_error_measured[y],steady_state_error_measured[y],settling_time[y],"
         "max_abs_torque[q1],drift_velocity[x],steady_state_error_measured[q1]\n"
      << "0,a,ok,,0,0,1,5a,0.00014,0.0001,0.8,25,0.002,0.003\n"
      << "1,b,ok,,0,0,1,5a,0.00014,0.0003,0.9,26,0.004,0.005\n";
  TableOptions mm;
  mm.units = "mm";
  mm.metrics = {"steady_state_error_measured[y]", "settling_time", "max_abs_torque",
                "drift_velocity", "steady_state_error_measured[q1]"};
  const std::string shown = RobustnessTable({ReadSummaryCsv((dir / "units.csv").string())}, mm);
  EXPECT_NE(shown.find("| step | paper | steady_state_error_measured[y] [mm] | settling_time[y] "
                       "[s] | max_abs_torque[q1] [N m] | drift_velocity[x] [mm/s] | "
                       "steady_state_error_measured[q1] [rad] | runs |"),
            std::string::npos)
      << shown;
  EXPECT_NE(shown.find("| 5a | steady_state_error_measured[y] = 0.14 mm | 0.2 ± 0.14 | 0.85 ± "
                       "0.071 | 25.5 ± 0.71 | 3 ± 1.4 | 0.004 ± 0.0014 | 2 |"),
            std::string::npos)
      << shown;
  mm.units = "inch";
  EXPECT_THROW(RobustnessTable({ReadSummaryCsv((dir / "units.csv").string())}, mm), InvalidInput);
  o.by = {"scenario"};
  o.metrics = {"nope"};
  EXPECT_THROW(RobustnessTable({ReadSummaryCsv(dir.string())}, o), InvalidInput);
}

}  // namespace
}  // namespace passivearm::experiments
