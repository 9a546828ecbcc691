// The estimators on synthetic linear regressions with known answers.
#include <gtest/gtest.h>

#include "passivearm/adaptive/gradient_estimator.hpp"
#include "passivearm/adaptive/recursive_least_squares.hpp"
#include "passivearm/model/error.hpp"
#include "passivearm/model/random.hpp"

namespace passivearm::adaptive {
namespace {

struct Problem {
  ParamVector truth, start;
  ParameterBounds bounds;
  Problem() {
    truth.resize(3);
    truth << 1.0, 0.24, 2.2;
    start = 1.3 * truth;
    bounds.lower = ParamVector::Zero(3);
    bounds.upper = ParamVector::Constant(3, INFINITY);
    bounds.scale = start.cwiseAbs();
  }
  // Two rows of random regressors and their exact torques.
  void Rows(Random& rng, double size, RegressorMatrix& phi, Vector& y) const {
    phi.resize(2, 3);
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 3; ++j) phi(i, j) = size * rng.Normal();
    y = phi * truth;
  }
};

TEST(RecursiveLeastSquares, ExactRowsGiveTheTruth) {
  const Problem pr;
  RecursiveLeastSquares rls(pr.start, pr.bounds, {});
  Random rng(1);
  RegressorMatrix phi;
  Vector y;
  for (int k = 0; k < 20; ++k) {
    pr.Rows(rng, 1.0, phi, y);
    EXPECT_TRUE(rls.Update(phi, y, 0b11, 0.002));
  }
  EXPECT_LT((rls.estimate() - pr.truth).cwiseQuotient(pr.truth).cwiseAbs().maxCoeff(), 1e-6);
}

TEST(RecursiveLeastSquares, CovarianceStaysWithinItsBoundsWithoutExcitation) {
  // Rows that excite only the first entry: forgetting would divide the other directions'
  // covariance through for ever; the trace bound stops it, and the estimates of the unexcited
  // entries do not move.
  const Problem pr;
  RecursiveLeastSquares::Options o;
  o.forgetting = 0.99;
  o.initial_covariance = 1.0;
  RecursiveLeastSquares rls(pr.start, pr.bounds, o);
  RegressorMatrix phi = RegressorMatrix::Zero(1, 3);
  Vector y(1);
  for (int k = 0; k < 5000; ++k) {
    phi(0, 0) = 1.0;
    y[0] = pr.truth[0];
    rls.Update(phi, y, 0b1, 0.002);
    ASSERT_LE(rls.covariance_trace(), 3.0 * (1 + 1e-12));
    ASSERT_GE(rls.covariance_trace(), 3e-6 * (1 - 1e-12));
  }
  EXPECT_NEAR(rls.estimate()[0], pr.truth[0], 1e-3);
  EXPECT_EQ(rls.estimate()[1], pr.start[1]);
  EXPECT_EQ(rls.estimate()[2], pr.start[2]);
}

TEST(RecursiveLeastSquares, ExcitationGateSkipsQuietSamples) {
  const Problem pr;
  RecursiveLeastSquares::Options o;
  o.excitation_threshold = 0.5;
  RecursiveLeastSquares rls(pr.start, pr.bounds, o);
  Random rng(2);
  RegressorMatrix phi;
  Vector y;
  pr.Rows(rng, 1e-3, phi, y);
  const double trace = rls.covariance_trace();
  EXPECT_FALSE(rls.Update(phi, y, 0b11, 0.002));
  EXPECT_EQ(rls.estimate(), pr.start);
  EXPECT_EQ(rls.covariance_trace(), trace);  // no forgetting either
  EXPECT_GT(rls.excitation(), 0.0);
  EXPECT_LT(rls.excitation(), 0.5);
  // The measure is the Frobenius norm of the normalised rows.
  EXPECT_NEAR(rls.excitation(), (phi * pr.bounds.scale.asDiagonal()).norm(), 1e-15);
}

TEST(RecursiveLeastSquares, ProjectionKeepsEntriesWithinTheBounds) {
  // Rows that say the second entry is -1: it stops at its lower bound 0.
  Problem pr;
  pr.truth[1] = -1.0;
  RecursiveLeastSquares rls(pr.start, pr.bounds, {});
  Random rng(3);
  RegressorMatrix phi;
  Vector y;
  for (int k = 0; k < 50; ++k) {
    pr.Rows(rng, 1.0, phi, y);
    rls.Update(phi, y, 0b11, 0.002);
    ASSERT_GE(rls.estimate().minCoeff(), 0.0);
  }
  EXPECT_EQ(rls.estimate()[1], 0.0);
}

TEST(GradientEstimator, ConvergesOnPersistentlyExcitingRows) {
  const Problem pr;
  GradientEstimator::Options o;
  o.gain = 200.0;
  GradientEstimator g(pr.start, pr.bounds, o, 0.002);
  Random rng(4);
  RegressorMatrix phi;
  Vector y;
  for (int k = 0; k < 5000; ++k) {
    pr.Rows(rng, 1.0, phi, y);
    g.Update(phi, y, 0b11, 0.002);
  }
  EXPECT_LT((g.estimate() - pr.truth).cwiseQuotient(pr.truth).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_THROW(GradientEstimator(pr.start, pr.bounds, {2000.0, 1e-4, 0.01}, 0.002), InvalidInput);
}

TEST(Estimator, BadOptionsAndBoundsAreRejected) {
  const Problem pr;
  RecursiveLeastSquares::Options o;
  o.forgetting = 1.5;
  EXPECT_THROW(RecursiveLeastSquares(pr.start, pr.bounds, o), InvalidInput);
  ParameterBounds b = pr.bounds;
  b.upper[0] = 0.5;  // the start lies outside
  EXPECT_THROW(RecursiveLeastSquares(pr.start, b, {}), InvalidInput);
}

}  // namespace
}  // namespace passivearm::adaptive
