// Point-to-point control with brakes, the 3-link cases, and control near dynamic singularities.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "passivearm/experiments/experiment.hpp"
#include "passivearm/experiments/io/config_yaml.hpp"
#include "passivearm/experiments/io/result_file.hpp"
#include "passivearm/experiments/prediction.hpp"
#include "passivearm/experiments/reproduce.hpp"
#include "passivearm/experiments/runner.hpp"
#include "scratch_directory.hpp"

namespace passivearm::experiments {
namespace {

namespace fs = std::filesystem;

struct SimRun {
  Recording rec;
  LoopResult result;
  Vector goal;
};

SimRun Simulate(const std::string& name) {
  const LoadedConfig lc = LoadExperimentFile(DefaultConfigsDir() + "/" + name + ".yaml");
  Experiment e(lc.config, lc.source);
  SimRun run;
  run.result = e.Run(run.rec);
  run.goal = e.goal();
  return run;
}

int SampleAt(const Recording& rec, double t) {
  return static_cast<int>(std::lround(t / (rec.time[1] - rec.time[0])));
}

TEST(PointToPoint, IdealPlantReachesTheGoalThroughThreePeriods) {
  const SimRun run = Simulate("fig2_ptp_ideal");
  ASSERT_EQ(run.result.status, RunStatus::kOk) << run.result.message;
  const Recording& rec = run.rec;
  const int last = rec.size - 1;
  EXPECT_LT(std::abs(rec.state_q(last, 1) - run.goal[1]), 1e-4);  // passive joint
  EXPECT_LT(std::abs(rec.state_q(last, 0) - run.goal[0]), 1e-5);  // active joint
  // Brakes ON (i) / OFF (ii) / ON (iii) as /control/brake records them.
  EXPECT_EQ(rec.brake(SampleAt(rec, 0.1), 1), 1);
  EXPECT_EQ(rec.brake(SampleAt(rec, 0.7), 1), 0);
  EXPECT_EQ(rec.brake(SampleAt(rec, 2.0), 1), 1);
  // The passive joint stands still while braked and moves while released.
  EXPECT_EQ(rec.state_q(SampleAt(rec, 0.19), 1), rec.state_q(0, 1));
  EXPECT_NE(rec.state_q(SampleAt(rec, 0.7), 1), rec.state_q(0, 1));
  EXPECT_EQ(rec.state_qd(SampleAt(rec, 2.5), 1), 0.0);
  // Period (i) really accelerates joint 1.
  EXPECT_GT(std::abs(rec.state_qd(SampleAt(rec, 0.19), 0)), 0.3);
}

TEST(PointToPoint, ThreeLinksOneActuatorReleasesTheBrakesOneAtATime) {
  const SimRun run = Simulate("three_link_ptp_sequential");
  ASSERT_EQ(run.result.status, RunStatus::kOk) << run.result.message;
  const Recording& rec = run.rec;
  const int last = rec.size - 1;
  for (int i = 0; i < 3; ++i)
    EXPECT_LT(std::abs(rec.state_q(last, i) - run.goal[i]), 1e-4) << "q" << i + 1;
  // Stage of joint 2: joint 3 braked; stage of joint 3: joint 2 braked; never both free.
  const int s2 = SampleAt(rec, 0.2 + 0.6), s3 = SampleAt(rec, 0.2 + 1.2 + 0.6);
  EXPECT_EQ(rec.brake(s2, 1), 0);
  EXPECT_EQ(rec.brake(s2, 2), 1);
  EXPECT_EQ(rec.brake(s3, 1), 1);
  EXPECT_EQ(rec.brake(s3, 2), 0);
  for (int k = 0; k < rec.size; ++k)
    EXPECT_GE(rec.brake(k, 1) + rec.brake(k, 2), 1) << "t " << rec.time[k];
}

TEST(ThreeLink, XAndYControlledWithTheOrientationCompensating) {
  const SimRun run = Simulate("three_link_xy");
  ASSERT_EQ(run.result.status, RunStatus::kOk) << run.result.message;
  const Recording& rec = run.rec;
  const int last = rec.size - 1;
  EXPECT_LT(std::abs(rec.p(last, 0) - 0.115), 1e-6);
  EXPECT_LT(std::abs(rec.p(last, 1) - 0.238), 1e-6);
  EXPECT_GT(std::abs(rec.p(last, 2) - rec.p(0, 2)), 1e-3);  // theta moved as the dynamics dictate
}

TEST(SingularityPolicy, FixedChoiceStopsWithAStatusAndTheFileWritten) {
  const LoadedConfig lc = LoadExperimentFile(DefaultConfigsDir() + "/singular_crossing_stop.yaml");
  const fs::path dir = passivearm::testing::ScratchPath("singular_stop");
  RunOptions o;
  o.output_dir = dir.string();
  const RunReport r = RunExperiment(lc.config, lc.source, o);
  EXPECT_EQ(r.status, RunStatus::kDynamicSingularity);
  const LogData log = ReadLog(r.output_path);
  EXPECT_EQ(log.status, "dynamic singularity");
  EXPECT_NE(log.message.find("refused"), std::string::npos);
  EXPECT_LT(log.time.size(), 2001);
  EXPECT_TRUE(log.tau.allFinite());
  EXPECT_LT(log.tau.cwiseAbs().maxCoeff(), 30.0);  // no blow-up
  EXPECT_FALSE(r.warnings.empty());                // the prediction saw it coming
}

TEST(SingularityPolicy, SwitchingCompletesContinuouslyWithoutNaN) {
  const SimRun run = Simulate("singular_crossing_switch");
  ASSERT_EQ(run.result.status, RunStatus::kOk) << run.result.message;
  const Recording& rec = run.rec;
  ASSERT_EQ(rec.size, 2001);
  EXPECT_TRUE(rec.tau.allFinite());
  EXPECT_TRUE(rec.p.allFinite());
  int switches = 0;
  std::vector<std::string> expected;  // the start of one sentence per switch, from the recording
  for (int k = 1; k < rec.size; ++k) {
    // The coordinates move continuously: no sample-to-sample jump beyond the motion's speed.
    EXPECT_LT((rec.p.row(k) - rec.p.row(k - 1)).cwiseAbs().maxCoeff(), 2e-3) << "t " << rec.time[k];
    if (rec.ref_coordinate(k, 0) != rec.ref_coordinate(k - 1, 0)) {
      ++switches;
      // Bumpless: the new reference starts where the newly controlled coordinate is.
      const int c = rec.ref_coordinate(k, 0);
      EXPECT_LT(std::abs(rec.ref_p(k, 0) - rec.measured_p(k, c)), 1e-9) << "t " << rec.time[k];
      char when[96];
      std::snprintf(when, sizeof(when), "t = %.3f s: %s", rec.time[k],
                    c == 0 ? "policy switch: controlling x instead of y" : "switched back");
      expected.push_back(when);
    }
  }
  EXPECT_GE(switches, 1);
  // Whichever coordinate it ends on, it tracks its reference, away from the singularity.
  const int last = rec.size - 1, c = rec.ref_coordinate(last, 0);
  EXPECT_LT(std::abs(rec.ref_p(last, 0) - rec.p(last, c)), 1e-4);
  EXPECT_GT(rec.singularity[last], 0.05);
  // The message records every switch, in order, at the sample where the coordinate changed.
  size_t at = 0;
  for (const std::string& sentence : expected) {
    at = run.result.message.find(sentence, at);
    EXPECT_NE(at, std::string::npos) << sentence << " in " << run.result.message;
  }
  EXPECT_EQ(std::count(run.result.message.begin(), run.result.message.end(), ';'), switches - 1);
}

TEST(SingularityPolicy, BrakeAndHold) {
  const SimRun run = Simulate("singular_crossing_brake");
  ASSERT_EQ(run.result.status, RunStatus::kOk) << run.result.message;
  const Recording& rec = run.rec;
  EXPECT_NE(run.result.message.find("brake"), std::string::npos);
  EXPECT_EQ(rec.brake(rec.size - 1, 1), 1);
  EXPECT_EQ(rec.state_qd(rec.size - 1, 1), 0.0);
  EXPECT_LT(std::abs(rec.state_qd(rec.size - 1, 0)), 1e-3);  // the arm is held
  EXPECT_TRUE(rec.tau.allFinite());
}

TEST(Prediction, QuietForTheFig5Step) {
  const LoadedConfig lc = LoadExperimentFile(DefaultConfigsDir() + "/fig5a_ideal.yaml");
  const Prediction p = PredictRun(lc.config);
  EXPECT_TRUE(p.warnings.empty());
  EXPECT_GT(p.min_measure, 0.05);
}

}  // namespace
}  // namespace passivearm::experiments
