// Identification on real hardware: the double_pendulum design C.0 recordings in
// data/double_pendulum_c0 (a two-link arm in a vertical plane, motor-reported torque, jittered
// sampling). Fitted on recordings 00-03, validated on 04-06, against two models nobody here
// fitted: the lab's published model_3.0, and an ordinary least-squares solve of the same
// structure on the same rows.
#include <gtest/gtest.h>

#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "passivearm/experiments/io/config_yaml.hpp"
#include "passivearm/experiments/io/csv_log.hpp"
#include "passivearm/experiments/log_conversion.hpp"
#include "passivearm/identification/equation_error.hpp"
#include "passivearm/identification/output_error.hpp"
#include "passivearm/model/dynamics.hpp"
#include "passivearm/model/random.hpp"

namespace passivearm::identification {
namespace {

const std::string kData = std::string(PASSIVEARM_SOURCE_DIR) + "/data/double_pendulum_c0/";

IdentificationLog Import(const std::vector<int>& recordings) {
  const experiments::CsvMap map = experiments::LoadCsvMap(kData + "map.yaml");
  std::vector<std::string> files;
  char name[64];
  for (int r : recordings) {
    std::snprintf(name, sizeof(name), "trajectory_%02d.csv", r);
    files.push_back(kData + name);
  }
  const experiments::ImportedLog im = experiments::ImportCsv(files, map);
  return experiments::ToIdentificationLog(im.log, "recordings", experiments::TorqueSource::kAuto);
}

Model LabModel() {
  return Model::FromDescription(experiments::LoadRobotFile(kData + "lab_model.yaml").chain);
}

TEST(RealArm, TheLabModelFileHasTheLabsEquationsOfMotion) {
  // The lab's own equations (model_3.0_parameters.yml), written out here, at random states.
  const double m1 = 0.6416937799349799, m2 = 0.563935954099688, r1 = 0.2, r2 = 0.3212669909674605,
               I1 = 0.02671076499939512, I2 = 0.053878129629650884, Ir = 9.937281205437459e-05,
               gr = 6.0, b1 = 0.001, b2 = 0.001, cf1 = 0.093, cf2 = 0.078, l1 = 0.2, g = 9.81;
  const Model model = LabModel();
  Random rng(7);
  for (int trial = 0; trial < 50; ++trial) {
    Vector q(2), qd(2), qdd(2), tau(2);
    for (int i = 0; i < 2; ++i) {
      q[i] = rng.Uniform(-3, 3);
      qd[i] = rng.Uniform(-5, 5);
      qdd[i] = rng.Uniform(-20, 20);
    }
    const double c2 = std::cos(q[1]), s2 = std::sin(q[1]);
    const double M11 = I1 + I2 + m2 * l1 * l1 + 2 * m2 * l1 * r2 * c2 + (gr * gr + 1) * Ir;
    const double M12 = I2 + m2 * l1 * r2 * c2 - gr * Ir, M22 = I2 + gr * gr * Ir;
    const double C1 = -2 * m2 * l1 * r2 * s2 * qd[0] * qd[1] - m2 * l1 * r2 * s2 * qd[1] * qd[1];
    const double C2 = m2 * l1 * r2 * s2 * qd[0] * qd[0];
    const double G1 =
        g * m1 * r1 * std::sin(q[0]) + g * m2 * (l1 * std::sin(q[0]) + r2 * std::sin(q[0] + q[1]));
    const double G2 = g * m2 * r2 * std::sin(q[0] + q[1]);
    const double F1 = b1 * qd[0] + cf1 * std::atan(100 * qd[0]);
    const double F2 = b2 * qd[1] + cf2 * std::atan(100 * qd[1]);
    InverseDynamics(model, q, qd, qdd, tau);
    EXPECT_NEAR(tau[0], M11 * qdd[0] + M12 * qdd[1] + C1 + G1 + F1, 1e-12);
    EXPECT_NEAR(tau[1], M12 * qdd[0] + M22 * qdd[1] + C2 + G2 + F2, 1e-12);
  }
}

TEST(RealArm, FitOnFourRecordingsPredictsTheOtherThreeBetterThanTheLabModel) {
  const Model model = LabModel();
  const IdentificationLog train = Import({0, 1, 2, 3}), test = Import({4, 5, 6});
  ASSERT_EQ(train.timing, TorqueTiming::kSampled);  // the motor-reported torque
  ASSERT_EQ(train.segment.maxCoeff(), 3);           // one segment per recording
  const Parametrization set = StandardSet(2);
  const Eigen::VectorXd start = model.theta();
  EquationErrorOptions o;
  o.free = set.names;
  // As `passivearm fit --params base`: the full set first, then the entries the data cannot
  // separate kept at the starting model's values.
  const FitResult full = FitEquationError(model, set, start, {train}, o);
  ASSERT_EQ(full.status, FitStatus::kNotIdentifiable);
  EXPECT_EQ(full.identifiability.rank, 11);
  for (const std::string& d : EntriesToKeep(full.identifiability, o.priors))
    o.free.erase(std::remove(o.free.begin(), o.free.end(), d), o.free.end());
  const FitResult fit = FitEquationError(model, set, start, {train}, o);
  ASSERT_EQ(fit.status, FitStatus::kOk) << fit.message;
  EXPECT_EQ(fit.rejected, 0);  // parallel filtering keeps every row
  const TorquePrediction ours = PredictTorque(model, set, fit.full, {}, {test}, o.filter, {});
  const TorquePrediction lab = PredictTorque(model, set, start, {}, {test}, o.filter, {});

  // Ordinary least squares of the same structure on the same (filtered) rows.
  const RegressionRows rows = BuildRegressionRows(model, set, {train}, o.filter, {}, true);
  const Eigen::VectorXd ols = rows.A.colPivHouseholderQr().solve(rows.b);
  const TorquePrediction plain = PredictTorque(model, set, ols, {}, {test}, o.filter, {});
  for (int j = 0; j < 2; ++j) {
    std::printf(
        "held-out NRMS joint %d (filtered | raw): fit %.4f | %.3f, lab %.4f | %.3f, "
        "plain LS %.4f | %.3f\n",
        j + 1, ours.nrms[j], ours.raw_nrms[j], lab.nrms[j], lab.raw_nrms[j], plain.nrms[j],
        plain.raw_nrms[j]);
    EXPECT_LE(ours.nrms[j], lab.nrms[j]) << "joint " << j + 1;
  }
  // Against plain least squares the residual-weighted fit (the default) wins on joint 2 and
  // loses on joint 1 by 0.3% (0.4760 vs 0.4746 when measured). Asserted as measured, so that a
  // change shows either way.
  EXPECT_LE(ours.nrms[1], plain.nrms[1]);
  EXPECT_LT(std::abs(ours.nrms[0] - plain.nrms[0]), 0.005);

  // `--weighting cv`: the weighting chosen on the training recordings alone, each predicted by
  // the fit on the other three. It chooses no weights (measured: mean summed NRMS² 1.428 against
  // 1.461 with them), and the fit then predicts the held-out recordings at least as well as the
  // lab's model and as plain least squares on both joints (the bounds on masses and friction and
  // the three entries kept from the lab model are what differ from plain least squares).
  EquationErrorOptions cv = o;
  cv.cross_validate_weighting = true;
  const FitResult chosen = FitEquationError(model, set, start, {train}, cv);
  ASSERT_EQ(chosen.status, FitStatus::kOk) << chosen.message;
  EXPECT_EQ(chosen.cv_folds, 4);
  EXPECT_FALSE(chosen.weighted);
  EXPECT_LT(chosen.cv_unweighted, chosen.cv_weighted);
  std::printf("cross-validation over 4 recordings, mean summed NRMS^2: weighted %.4f, none %.4f\n",
              chosen.cv_weighted, chosen.cv_unweighted);
  const TorquePrediction selected =
      PredictTorque(model, set, chosen.full, {}, {test}, o.filter, {});
  for (int j = 0; j < 2; ++j) {
    std::printf(
        "held-out NRMS joint %d, weighting by cross-validation: %.6f (lab %.6f, plain LS "
        "%.6f)\n",
        j + 1, selected.nrms[j], lab.nrms[j], plain.nrms[j]);
    EXPECT_LE(selected.nrms[j], lab.nrms[j]) << "joint " << j + 1;
    EXPECT_LE(selected.nrms[j], plain.nrms[j]) << "joint " << j + 1;
  }
  // Per recording, for docs/identification.md.
  for (int r = 4; r <= 6; ++r) {
    const IdentificationLog one = Import({r});
    const TorquePrediction a = PredictTorque(model, set, fit.full, {}, {one}, o.filter, {});
    const TorquePrediction b = PredictTorque(model, set, start, {}, {one}, o.filter, {});
    const TorquePrediction c = PredictTorque(model, set, ols, {}, {one}, o.filter, {});
    const TorquePrediction d = PredictTorque(model, set, chosen.full, {}, {one}, o.filter, {});
    std::printf(
        "recording %02d NRMS joint 1 / 2: fit %.3f / %.3f, cv-weighted fit %.3f / %.3f, lab "
        "%.3f / %.3f, plain LS %.3f / %.3f\n",
        r, a.nrms[0], a.nrms[1], d.nrms[0], d.nrms[1], b.nrms[0], b.nrms[1], c.nrms[0], c.nrms[1]);
  }
}

// Output error on real recordings, whose cost (the model's error, not noise) creeps down for
// many iterations: the fit stops by its statistical test, not at the iteration limit, and what
// it stops at is a fixed point: started again from its π (the windows' initial states taken
// from the log again, so from a cost ten times higher), it ends within a small fraction of each
// standard deviation (the test stops where an iteration moves the estimate by about 1/100 of one).
TEST(RealArm, OutputErrorConvergesToAFixedPointOnRealRecordings) {
  const Model model = LabModel();
  const IdentificationLog log = Import({0, 1, 2, 3});
  const Parametrization set = StandardSet(2);
  EquationErrorOptions o;
  o.free = set.names;
  const FitResult full = FitEquationError(model, set, model.theta(), {log}, o);
  for (const std::string& d : EntriesToKeep(full.identifiability, o.priors))
    o.free.erase(std::remove(o.free.begin(), o.free.end(), d), o.free.end());
  const FitResult ee = FitEquationError(model, set, model.theta(), {log}, o);
  ASSERT_EQ(ee.status, FitStatus::kOk) << ee.message;
  const FitResult oe = FitOutputError(model, set, ee.full, {log}, o, OutputErrorOptions{});
  ASSERT_EQ(oe.status, FitStatus::kOk) << oe.message;
  const FitResult again = FitOutputError(model, set, oe.full, {log}, o, OutputErrorOptions{});
  ASSERT_EQ(again.status, FitStatus::kOk) << again.message;
  ASSERT_EQ(again.estimate.size(), oe.estimate.size());
  for (int k = 0; k < oe.estimate.size(); ++k) {
    ASSERT_GT(oe.stddev[k], 0.0) << oe.names[k];
    EXPECT_LT(std::abs(again.estimate[k] - oe.estimate[k]), 0.05 * oe.stddev[k]) << oe.names[k];
  }
}

// The physical parametrisation: where the free estimate is physical it changes nothing; where a
// prior pulls I2 below (mx2² + my2²) / m2 the free estimate follows it and is not physical,
// while the physical fit keeps the prior's I2 and moves the first moments to stay physical.
TEST(RealArm, PhysicalFitKeepsTheInertiaAboutTheCentreOfMassNonNegative) {
  const Model model = LabModel();
  const IdentificationLog train = Import({0, 1, 2, 3});
  const Parametrization set = StandardSet(2);
  const Eigen::VectorXd start = model.theta();
  EquationErrorOptions o;
  o.free = set.names;
  const FitResult full = FitEquationError(model, set, start, {train}, o);
  for (const std::string& d : EntriesToKeep(full.identifiability, o.priors))
    o.free.erase(std::remove(o.free.begin(), o.free.end(), d), o.free.end());
  const FitResult free_fit = FitEquationError(model, set, start, {train}, o);
  ASSERT_EQ(free_fit.status, FitStatus::kOk);
  ASSERT_EQ(PhysicalViolation(set.ToStandard(free_fit.full)), "");
  EquationErrorOptions physical = o;
  physical.physical = true;
  const FitResult same = FitEquationError(model, set, start, {train}, physical);
  ASSERT_EQ(same.status, FitStatus::kOk) << same.message;
  for (int k = 0; k < set.size(); ++k)
    EXPECT_NEAR(same.full[k], free_fit.full[k], 1e-6 * (1e-3 + std::abs(free_fit.full[k])))
        << set.names[k];

  const auto at = [&](const FitResult& r, const std::string& name) {
    return r.full[set.IndexOf(name)];
  };
  const double shift =
      (std::pow(at(free_fit, "mx2"), 2) + std::pow(at(free_fit, "my2"), 2)) / at(free_fit, "m2");
  o.priors["I2"] = {0.5 * shift, 1e-6};  // a (wrong) belief: half the smallest physical I2
  physical.priors = o.priors;
  const FitResult pulled = FitEquationError(model, set, start, {train}, o);
  ASSERT_EQ(pulled.status, FitStatus::kOk);
  EXPECT_NE(PhysicalViolation(set.ToStandard(pulled.full)), "");
  const FitResult kept = FitEquationError(model, set, start, {train}, physical);
  ASSERT_EQ(kept.status, FitStatus::kOk) << kept.message;
  EXPECT_EQ(PhysicalViolation(set.ToStandard(kept.full)), "");
  const double com = at(kept, "I2") -
                     (std::pow(at(kept, "mx2"), 2) + std::pow(at(kept, "my2"), 2)) / at(kept, "m2");
  EXPECT_GE(com, 0.0);
  EXPECT_NEAR(at(kept, "I2"), 0.5 * shift, 1e-3 * shift);  // the prior still holds I2
  // Not asserted: that it is the best physical point. Started from elsewhere the physical fit
  // ends elsewhere in a flat valley (on these logs up to 10% apart in the first moments at
  // costs within 0.5%), so the fit starts also from the free optimum moved onto the boundary
  // and keeps the better end: never worse than that projection, not certified optimal.
}

}  // namespace
}  // namespace passivearm::identification
