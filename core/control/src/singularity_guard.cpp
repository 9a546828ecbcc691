#include "passivearm/control/singularity_guard.hpp"

#include <cmath>

#include "passivearm/model/error.hpp"

namespace passivearm {
namespace {

OperationalController::Options Alternate(const Model& model, const OperationalCoordinates& coords,
                                         const OperationalController::Options& primary,
                                         const std::vector<std::string>& alternate) {
  OperationalController::Options o = primary;
  if (!alternate.empty()) {
    o.controlled = alternate;
    return o;
  }
  o.controlled.clear();
  for (const std::string& name : coords.Names()) {
    bool used = false;
    for (const auto& p : primary.controlled) used = used || p == name;
    if (!used && static_cast<int>(o.controlled.size()) < model.num_active())
      o.controlled.push_back(name);
  }
  return o;
}

// The law on the alternate coordinates; a bad choice is reported as `alternate` (given or by
// default), not as the primary law's `controlled`.
OperationalController AlternateLaw(const Model& model, const OperationalCoordinates& coords,
                                   const OperationalController::Options& primary,
                                   const SingularityGuard::Options& guard) {
  guard.ValidateAlternate(coords, primary.controlled, model.num_active());
  const std::vector<std::string>& alternate = guard.alternate;
  const OperationalController::Options o = Alternate(model, coords, primary, alternate);
  try {
    return OperationalController(model, coords, o, nullptr);
  } catch (const InvalidInput& e) {
    std::string names;
    for (const auto& c : o.controlled) names += (names.empty() ? "" : ", ") + c;
    throw InvalidInput("alternate", std::string("the alternate coordinates [") + names + "] (" +
                                        (alternate.empty() ? "by default" : "as given") +
                                        "): " + e.message());
  }
}

std::shared_ptr<const Reference> Hold(int r) {
  std::vector<std::shared_ptr<const ScalarProfile>> p;
  for (int k = 0; k < r; ++k) p.push_back(std::make_shared<StepProfile>(0.0, 0.0, 0.0));
  return std::make_shared<Reference>(p);
}

}  // namespace

const char* ToString(SingularityGuard::Policy policy) { return NameOf(policy); }

SingularityGuard::Policy ParseSingularityPolicy(const std::string& name, const std::string& field) {
  return ParseName<SingularityGuard::Policy>(name, field);
}

void SingularityGuard::Options::Validate() const {
  Require(act_threshold >= 0.0 && act_threshold < 1.0, "act_threshold", "a value in [0, 1)",
          act_threshold);
  Require(return_threshold > act_threshold && return_threshold < 1.0, "return_threshold",
          "a value in (act_threshold, 1)", return_threshold);
  Require(std::isfinite(replan_time) && replan_time > 0.0, "replan_time", "a time > 0 s",
          replan_time);
}

void SingularityGuard::Options::ValidateAlternate(const OperationalCoordinates& coordinates,
                                                  const std::vector<std::string>& controlled,
                                                  int r) const {
  if (alternate.empty()) return;
  CoordinateIndices(coordinates, alternate, r, "alternate");
  for (size_t k = 0; k < alternate.size(); ++k) {
    for (const std::string& c : controlled) {
      Require(alternate[k] != c, "alternate[" + std::to_string(k) + "]",
              "a coordinate that is not controlled already", alternate[k]);
    }
  }
}

SingularityGuard::SingularityGuard(const Model& model, const OperationalCoordinates& coordinates,
                                   const OperationalController::Options& law,
                                   std::shared_ptr<const Reference> reference,
                                   const Options& options)
    : options_((options.Validate(), options)),
      coords_(coordinates),
      reference_(std::move(reference)),
      primary_(model, coordinates, law, reference_),
      alternate_(AlternateLaw(model, coordinates, law, options)),
      primary_coupling_(model, primary_.controlled()),
      alternate_coupling_(model, alternate_.controlled()) {
  Require(law.algorithm == OperationalAlgorithm::kDense || options_.policy == Policy::kStop,
          "algorithm",
          "dense with singularity_policy " + std::string(NameOf(options_.policy)) +
              " (the guard's thresholds read the dense coupling measure)",
          NameOf(law.algorithm));
  Require(options_.act_threshold > law.singularity_threshold || options_.policy == Policy::kStop,
          "act_threshold",
          "a value above the law's singularity_threshold " + NumberText(law.singularity_threshold),
          options_.act_threshold);
  const int r = model.num_active();
  BrakeEngagedController::Options h;
  static_cast<FeedbackOptions&>(h) = law;
  hold_ = std::make_unique<BrakeEngagedController>(
      model, OperationalCoordinates::JointAngles(model), h, Hold(r));
  replanned_.resize(r);
  yd_.setZero(r);
  ydv_.setZero(r);
  ydd_.setZero(r);
}

void SingularityGuard::Reset() {
  primary_.Reset();
  alternate_.Reset();
  hold_->Reset();
  mode_ = Mode::kPrimary;
  clock_.Reset();
}

double SingularityGuard::Measure(const OperationalController& law, const Vector& q,
                                 const Vector& qd, CouplingData* data) const {
  return EvaluateCoupling(law.model(), coords_, q, qd, law.options().kinematic_threshold, data)
      .coupling_measure;
}

const ControlOutput& SingularityGuard::Step(double t, const Vector& q, const Vector& qd,
                                            JointMask engaged) {
  const double dt = clock_.Advance(t);
  const int r = static_cast<int>(yd_.size());
  auto replan = [&](const IndexList& idx, double t1, bool rejoin) {
    coords_.Evaluate(q, qd, &p_, &J_, &jdqd_);
    pd_ = J_ * qd;
    for (int k = 0; k < r; ++k) {
      const int c = idx[k];
      double goal = p_[c] + 0.5 * pd_[c] * (t1 - t), v1 = 0.0, a1 = 0.0;
      if (rejoin) {
        const ScalarProfile& prof = *reference_->profile(k);
        const ReferenceSample s = prof.Evaluate(t1);
        goal = s.position, v1 = s.velocity, a1 = s.acceleration;
      }
      replanned_[k] = Quintic(t, p_[c], pd_[c], 0.0, t1, goal, v1, a1);
    }
  };
  auto follow = [&](OperationalController& law) -> const ControlOutput& {
    for (int k = 0; k < r; ++k) {
      const ReferenceSample s = replanned_[k].Evaluate(t);
      yd_[k] = s.position, ydv_[k] = s.velocity, ydd_[k] = s.acceleration;
    }
    return law.Compute(q, qd, yd_, ydv_, ydd_, dt);
  };

  if (mode_ == Mode::kHold) {
    for (int k = 0; k < r; ++k) yd_[k] = hold_q_[k];
    ydv_.setZero();
    ydd_.setZero();
    out_ = hold_->Compute(q, qd, yd_, ydv_, ydd_, dt);
    // Report the primary coordinates, held where the brakes caught them.
    out_.coordinate = primary_.controlled();
    out_.reference = hold_p_;
    out_.reference_velocity.setZero(r);
    out_.reference_acceleration.setZero(r);
    out_.request_brakes = true;
    return out_;
  }
  if (mode_ == Mode::kAlternate) {
    const double back = Measure(primary_, q, qd, &primary_coupling_);
    if (back > options_.return_threshold && t - mode_since_ >= options_.replan_time) {
      mode_ = Mode::kRejoin;
      mode_since_ = t;
      ++switches_;
      primary_.Reset();
      replan(primary_.controlled(), t + options_.replan_time, true);
    } else {
      out_ = follow(alternate_);
      out_.request_brakes = false;
      return out_;
    }
  }
  if (mode_ == Mode::kRejoin && t >= mode_since_ + options_.replan_time) mode_ = Mode::kPrimary;

  // The policy acts where the primary measure is low, and where the primary law refuses
  // although it is not (it diverges, or the arm crossed a singular set between samples).
  auto primary_step = [&]() -> const ControlOutput& {
    out_ = mode_ == Mode::kRejoin ? follow(primary_) : primary_.Step(t, q, qd, engaged);
    out_.request_brakes = false;
    return out_;
  };
  const bool low = Measure(primary_, q, qd, &primary_coupling_) < options_.act_threshold;
  if (options_.policy == Policy::kStop) return primary_step();
  if (!low && !IsSingularity(primary_step().status)) return out_;
  if (options_.policy == Policy::kSwitch &&
      Measure(alternate_, q, qd, &alternate_coupling_) > options_.act_threshold) {
    mode_ = Mode::kAlternate;
    mode_since_ = t;
    ++switches_;
    alternate_.Reset();
    replan(alternate_.controlled(), t + options_.replan_time, false);
    out_ = follow(alternate_);
    out_.request_brakes = false;
    return out_;
  }
  if (options_.policy == Policy::kBrake) {
    mode_ = Mode::kHold;
    hold_->Reset();
    hold_q_.resize(r);
    hold_p_.resize(r);
    coords_.Evaluate(q, qd, &p_, nullptr, nullptr);
    for (int k = 0; k < r; ++k) {
      hold_q_[k] = q[hold_->model().active_joints()[k]];
      hold_p_[k] = p_[primary_.controlled()[k]];
    }
    return Step(t, q, qd, engaged);
  }
  // No way out (the alternate coordinates are singular too): the primary law decides.
  return low ? primary_step() : out_;
}

}  // namespace passivearm
