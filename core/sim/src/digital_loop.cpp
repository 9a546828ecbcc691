#include "passivearm/sim/digital_loop.hpp"

#include <cmath>
#include <limits>

#include "passivearm/control/supervisor.hpp"
#include "passivearm/model/error.hpp"

namespace passivearm {

const char* ToString(RunStatus status) { return NameOf(status); }

RunStatus RunStatusOf(ControlStatus status) {
  switch (status) {
    case ControlStatus::kOk:
      return RunStatus::kOk;
    case ControlStatus::kDynamicSingularity:
      return RunStatus::kDynamicSingularity;
    case ControlStatus::kKinematicSingularity:
      return RunStatus::kKinematicSingularity;
    case ControlStatus::kInvalidMeasurement:
      return RunStatus::kInvalidMeasurement;
  }
  PASSIVEARM_CHECK(false);
  return RunStatus::kOk;
}

void LoopOptions::Validate() const {
  Require(std::isfinite(sample_time) && sample_time > 0.0, "sample_time", "a time > 0 s",
          sample_time);
  Require(std::isfinite(duration) && duration >= sample_time, "duration",
          "a time >= sample_time (" + NumberText(sample_time) + " s)", duration);
  Require(std::isfinite(jitter) && jitter >= 0.0 && jitter < 0.5 * sample_time, "sample_jitter",
          "a time in [0, sample_time / 2) s", jitter);
  Require(duration / sample_time <= 1e8, "duration", "at most 1e8 samples (duration / sample_time)",
          duration / sample_time);
}

int LoopOptions::num_samples() const {
  return static_cast<int>(std::llround(duration / sample_time)) + 1;
}

namespace {

// Row k of `m` from `v` (CopyEntries: a vectorised loop's set-up cost the two-joint arm's
// eight rows a sample about 115 instructions more than the copies).
void SetRow(RowMatrix& m, int k, const Vector& v) {
  PASSIVEARM_CHECK(v.size() == m.cols());
  CopyEntries(v.data(), static_cast<int>(v.size()), m.row(k).data());
}

// Sample k of the record: the plant's and the measured state, the commanded and applied torque,
// the brakes, the operational coordinates, the law's reference, diagnostics and energies.
void RecordSample(int k, double t, const Plant& plant, const Vector& qm, const Vector& qdm,
                  const Vector& applied, const ControlOutput& out, bool all_braked,
                  const OperationalCoordinates& coordinates, Recording& rec) {
  const int n = plant.model().dof();
  const int r = static_cast<int>(rec.ref_p.cols());
  Vector p;
  rec.time[k] = t;
  SetRow(rec.state_q, k, plant.q());
  SetRow(rec.state_qd, k, plant.qd());
  SetRow(rec.measured_q, k, qm);
  SetRow(rec.measured_qd, k, qdm);
  SetRow(rec.tau, k, out.tau);
  SetRow(rec.tau_applied, k, applied);
  for (int i = 0; i < n; ++i) rec.brake(k, i) = (plant.engaged() >> i) & 1u;
  coordinates.Evaluate(plant.q(), plant.qd(), &p, nullptr, nullptr);
  SetRow(rec.p, k, p);
  // Ideal sensors measure the state itself: the same coordinates, without a second pass.
  if (qm != plant.q() || qdm != plant.qd()) coordinates.Evaluate(qm, qdm, &p, nullptr, nullptr);
  SetRow(rec.measured_p, k, p);
  for (int c = 0; c < r && c < out.reference.size(); ++c) {
    rec.ref_p(k, c) = out.reference[c];
    rec.ref_pd(k, c) = out.reference_velocity[c];
    rec.ref_pdd(k, c) = out.reference_acceleration[c];
    rec.ref_coordinate(k, c) = out.coordinate[c];
  }
  if (all_braked) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    rec.singularity[k] = rec.det_m2h1[k] = rec.det_j[k] = nan;
  } else {
    rec.singularity[k] = out.singularity.coupling_measure;
    rec.det_m2h1[k] = out.singularity.det_coupling;
    rec.det_j[k] = out.singularity.det_jacobian;
  }
  rec.control_status[k] = static_cast<int>(out.status);
  rec.kinetic_energy[k] = plant.KineticEnergy();
  rec.work_in[k] = plant.work_in();
  rec.work_loss[k] = plant.work_loss();
  rec.lock_loss[k] = plant.lock_loss();
}

}  // namespace

DigitalLoop::DigitalLoop(const LoopOptions& options, LoopParts parts)
    : options_(options), parts_(std::move(parts)) {
  options_.Validate();
  PASSIVEARM_CHECK(parts_.plant && parts_.sensors && parts_.actuator && parts_.released &&
                   parts_.coordinates && parts_.num_controlled > 0);
}

LoopResult DigitalLoop::Run(Recording& rec, const std::function<void(double)>& progress) {
  Plant& plant = *parts_.plant;
  const Model& structure = plant.model();
  const int n = structure.dof(), r = parts_.num_controlled;
  const int N = options_.num_samples();
  const double T = options_.sample_time;
  Supervisor supervisor(structure, parts_.brakes, parts_.released, parts_.braked);
  const JointMask passive = supervisor.passive();
  const JointMask active = ((JointMask{1} << n) - 1) & ~passive;

  rec.Allocate(N, n, r);
  rec.coordinate_names = parts_.coordinates->Names();
  Random rng(options_.seed);
  Random timing(options_.seed ^ 0x6a09e667f3bcc908ULL);
  auto sample_time = [&](int k) {
    return k == 0 ? 0.0
                  : k * T + (options_.jitter > 0 ? timing.Uniform(-1, 1) * options_.jitter : 0);
  };
  double t_next = 0.0;
  LoopResult result;
  Vector qm, qdm, applied, previous = Vector::Zero(n);
  size_t next_event = 0;
  const int progress_every = std::max(1, N / 100);

  for (int k = 0; k < N; ++k) {
    const double t = t_next;
    if (k + 1 < N) t_next = sample_time(k + 1);
    while (next_event < parts_.events.size() && parts_.events[next_event].time <= t + 5e-10) {
      plant.SetModel(parts_.events[next_event].model);
      ++next_event;
    }
    const JointMask engaged = supervisor.BrakesAt(t);
    if (engaged != plant.engaged()) plant.SetBrakes(engaged);
    parts_.sensors->Measure(plant.q(), plant.qd(), rng, qm, qdm);
    const ControlOutput& out = supervisor.Step(t, qm, qdm, plant.engaged());
    const bool all_braked = supervisor.braked_law_active();
    if (supervisor.brakes_just_requested()) {
      plant.SetBrakes(supervisor.brakes());
      result.message += std::string(result.message.empty() ? "" : "; ") +
                        "every brake engaged at t = " + NumberText(t, 6) +
                        " s by the law (singularity policy)";
    }
    const Vector& command = out.tau;
    parts_.actuator->Apply(options_.delay_one_sample ? previous : command, active, rng, applied);

    RecordSample(k, t, plant, qm, qdm, applied, out, all_braked, *parts_.coordinates, rec);
    result.samples = k + 1;
    if (parts_.on_sample) parts_.on_sample(k, rec);

    if (out.status != ControlStatus::kOk) {
      result.status = RunStatusOf(out.status);
      result.message += std::string(result.message.empty() ? "" : "; ") + "the " +
                        (all_braked ? "brake-engaged" : "released") +
                        " law refused at t = " + NumberText(t, 6) + " s (" + ToString(out.status) +
                        ", normalised measure " + NumberText(out.singularity.coupling_measure, 6) +
                        ")";
      if (*out.refusal) result.message += std::string(": ") + out.refusal;
      break;
    }
    if (progress && (k % progress_every == 0)) progress(static_cast<double>(k) / N);
    if (k == N - 1) break;
    plant.SetTorque(applied);
    if (!plant.Advance(t_next)) {
      result.status = RunStatus::kIntegratorFailure;
      result.message += std::string(result.message.empty() ? "" : "; ") + plant.error();
      break;
    }
    CopyEntries(command, previous);
  }
  rec.integrator = plant.stats();
  rec.Truncate(result.samples);
  if (progress) progress(1.0);
  return result;
}

}  // namespace passivearm
