#include "passivearm/joint_space_controller.hpp"

#include <algorithm>

#include "passivearm/error.hpp"

namespace passivearm {

std::vector<std::string> JointSpaceController::Options::ResolvedPsi(const Model& model) const {
  if (!psi.empty()) return psi;
  std::vector<std::string> out;
  for (int k = 0; k < model.num_passive(); ++k) {
    out.push_back(Coordinate::Joint(model.passive_joints()[k]).Name());
  }
  const int extra = 2 * model.num_active() - model.dof();
  for (int k = 0; k < extra; ++k) {
    out.push_back(Coordinate::Joint(model.active_joints()[k]).Name());
  }
  return out;
}

void JointSpaceController::Options::Validate(const Model& model) const {
  const std::vector<std::string> resolved = ResolvedPsi(model);
  for (int k = 0; k < model.num_passive(); ++k) {
    const std::string name = Coordinate::Joint(model.passive_joints()[k]).Name();
    Require(std::find(resolved.begin(), resolved.end(), name) != resolved.end(), "psi",
            "every passive joint in psi (missing " + name + ")", "a psi without it");
  }
  try {
    ToOperational(model, *this).Validate(model, OperationalCoordinates::JointAngles(model));
  } catch (const InvalidInput& e) {
    // The operational law calls ψ "controlled"; report it under this law's name.
    std::string field = e.field(), what = e.what();
    if (field.rfind("controlled", 0) == 0) {
      field = "psi" + field.substr(10);
      what = field + what.substr(e.field().size());
      throw InvalidInput(field, what.substr(field.size() + 2));
    }
    throw;
  }
}

OperationalController::Options JointSpaceController::ToOperational(const Model& model,
                                                                   const Options& o) {
  OperationalController::Options op;
  static_cast<FeedbackOptions&>(op) = o;
  op.controlled = o.ResolvedPsi(model);
  op.singularity_threshold = o.singularity_threshold;
  op.kinematic_threshold = 0.0;  // J = I
  return op;
}

JointSpaceController::JointSpaceController(const Model& model, const Options& options,
                                           std::shared_ptr<const Reference> reference)
    : law_((options.Validate(model), model), OperationalCoordinates::JointAngles(model),
           ToOperational(model, options), std::move(reference)) {}

}  // namespace passivearm
