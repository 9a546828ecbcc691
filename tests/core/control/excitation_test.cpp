// The excitation law against its defining multi-sine, written out here independently.
#include "passivearm/control/excitation.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "paper_arm_closed_form.hpp"
#include "passivearm/model/error.hpp"

namespace passivearm {
namespace {

TEST(ExcitationController, IsTheSchroederMultiSineOnActiveJointsOnly) {
  // Joints 0 and 2 active, 1 passive: two amplitudes, one per active joint.
  const Model model = Model::FromDescription(UniformChain({true, false, true}));
  ExcitationController::Options o;
  o.amplitude = {2.0, 0.5};
  o.frequencies = {0.4, 1.1, 2.9};
  ExcitationController law(model, o);
  const Vector q = Vector::Constant(3, 0.2), qd = Vector::Zero(3);
  double largest = 0.0;
  for (double t = 0.0; t < 5.0; t += 0.0123) {
    const double s = (std::sin(2 * M_PI * 0.4 * t) + std::sin(2 * M_PI * 1.1 * t) +
                      std::sin(2 * M_PI * 2.9 * t - 2 * M_PI / 3)) /
                     3.0;
    const ControlOutput& out = law.Step(t, q, qd, 0);
    ASSERT_EQ(out.status, ControlStatus::kOk);
    EXPECT_NEAR(out.tau[0], 2.0 * s, 1e-13) << "t = " << t;
    EXPECT_EQ(out.tau[1], 0.0);
    EXPECT_NEAR(out.tau[2], 0.5 * s, 1e-13);
    largest = std::max(largest, std::abs(out.tau[0]));
  }
  EXPECT_LE(largest, 2.0);
  EXPECT_GT(largest, 1.0);  // it does excite
}

// Its diagnostics are the joint-space coupling of eq. 5 on the paper's arm: det M21 = M(ψ, φ)
// and the measure |M21| / ‖M's passive row‖, against the closed form of eq. 17; NaN while braked.
TEST(ExcitationController, DiagnosticsAreTheJointSpaceCouplingOfTheArm) {
  const Model model = Model::FromDescription(PaperArm());
  ExcitationController law(model, {});
  Matrix M;
  Vector b;
  for (double psi : {0.3, 1.2, 2.0, -0.7}) {
    Vector q(2), qd(2);
    q << 0.4, psi;
    qd << 0.2, -0.1;
    testing::PaperClosedForm(qd[0], psi, qd[1], 0.0, M, b);
    const SingularityReport& s = law.Step(0.1, q, qd, 0).singularity;
    EXPECT_NEAR(s.det_coupling, M(1, 0), 1e-12) << psi;
    EXPECT_NEAR(s.coupling_measure, std::abs(M(1, 0)) / M.row(1).norm(), 1e-12) << psi;
    EXPECT_EQ(s.jacobian_measure, 1.0);
    EXPECT_TRUE(std::isnan(law.Step(0.1, q, qd, JointMask{1} << 1).singularity.coupling_measure));
  }
}

TEST(ExcitationController, OptionsNameTheBadField) {
  const Model model = Model::FromDescription(PaperArm());
  auto field_of = [&](ExcitationController::Options o) -> std::string {
    try {
      ExcitationController law(model, o);
    } catch (const InvalidInput& e) {
      return e.field();
    }
    return "";
  };
  ExcitationController::Options o;
  o.amplitude = {1.0, 2.0};  // the paper arm has one active joint
  EXPECT_EQ(field_of(o), "excitation_amplitude");
  o.amplitude = {-1.0};
  EXPECT_EQ(field_of(o), "excitation_amplitude[0]");
  o = {};
  o.frequencies = {};
  EXPECT_EQ(field_of(o), "excitation_frequencies");
  o.frequencies = {1.0, 0.0};
  EXPECT_EQ(field_of(o), "excitation_frequencies[1]");
}

}  // namespace
}  // namespace passivearm
