// An adaptive control step (filtered rows, estimator update, θ̂ into the law, the law's step)
// allocates nothing on the heap.
#include <gtest/gtest.h>

#include "alloc_counter.hpp"
#include "passivearm/adaptive/adaptive_controller.hpp"
#include "passivearm/adaptive/gradient_estimator.hpp"
#include "passivearm/adaptive/recursive_least_squares.hpp"
#include "passivearm/control/operational_controller.hpp"

namespace passivearm::adaptive {
namespace {

std::unique_ptr<AdaptiveController> PaperArmAdaptive(bool rls) {
  const Model model = Model::FromDescription(PaperArm());
  const Parametrization rod = RodStructuredSet(model);
  const Eigen::VectorXd values = RodParametersOf(PaperArm());
  const Parametrization set = SelectParameters(rod, values, {"m2", "JM1", "D1", "mt"});
  Eigen::VectorXd start(4);
  for (int k = 0; k < 4; ++k) start[k] = values[rod.IndexOf(set.names[k])];
  const ParameterBounds b = DefaultBounds(set, start, rod.names, values);
  std::unique_ptr<Estimator> est;
  if (rls) {
    est = std::make_unique<RecursiveLeastSquares>(start, b, RecursiveLeastSquares::Options{});
  } else {
    est = std::make_unique<GradientEstimator>(start, b, GradientEstimator::Options{}, 0.002);
  }
  auto ref = std::make_shared<Reference>(std::vector<std::shared_ptr<const ScalarProfile>>{
      std::make_shared<SinusoidProfile>(0, 0.05, 0.5, 0)});
  auto law = std::make_unique<OperationalController>(
      model, OperationalCoordinates::Cartesian(model), OperationalController::Options{}, ref);
  return std::make_unique<AdaptiveController>(model, set, start, std::move(law), std::move(est),
                                              FilteredRegression::Options{},
                                              AdaptiveController::Options{});
}

TEST(NoAllocation, AdaptiveStepPaperArm) {
  for (const bool rls : {true, false}) {
    auto c = PaperArmAdaptive(rls);
    Vector q(2), qd(2);
    q << -0.6, 1.5;
    qd << 0.1, 0.2;
    for (int k = 0; k < 300; ++k) c->Step(0.002 * k, q, qd, 0);  // past the filter's settling
    const std::size_t before = passivearm::testing::AllocationCount();
    for (int k = 300; k < 400; ++k) {
      q[0] += 1e-3, qd[1] -= 1e-3;
      c->Step(0.002 * k, q, qd, 0);
    }
    EXPECT_EQ(passivearm::testing::AllocationCount() - before, 0u) << (rls ? "rls" : "gradient");
    EXPECT_GT(c->excitation(), 0.0);
  }
}

}  // namespace
}  // namespace passivearm::adaptive
