#include "passivearm/model/operational_coordinates.hpp"

#include <cmath>

#include "passivearm/model/error.hpp"
#include "passivearm/model/fast_sincos.hpp"

namespace passivearm {

std::string Coordinate::Name() const {
  switch (kind) {
    case Kind::kTipX:
      return "x";
    case Kind::kTipY:
      return "y";
    case Kind::kTipAngle:
      return "theta";
    case Kind::kJointAngle:
      return "q" + std::to_string(joint + 1);
  }
  return "?";
}

int JointNumber(const std::string& name) {
  if (name.size() < 2 || name.size() > 4 || name[0] != 'q' || name[1] == '0') return -1;
  int k = 0;
  for (size_t i = 1; i < name.size(); ++i) {
    if (name[i] < '0' || name[i] > '9') return -1;
    k = 10 * k + (name[i] - '0');
  }
  return k;
}

Coordinate Coordinate::Parse(const std::string& name, const std::string& field) {
  if (name == "x") return TipX();
  if (name == "y") return TipY();
  if (name == "theta") return TipAngle();
  const int j = JointNumber(name);
  if (j >= 1) return Joint(j - 1);
  ThrowExpected(field, "a coordinate name (x, y, theta, q1, q2, ...)", "'" + name + "'");
}

OperationalCoordinates::OperationalCoordinates(const Model& model,
                                               const std::vector<Coordinate>& coordinates) {
  const int n = model.dof();
  Require(static_cast<int>(coordinates.size()) == n, "coordinates",
          std::to_string(n) + " coordinates (one per joint)", coordinates.size());
  size_ = n;
  lengths_ = model.lengths();
  for (int k = 0; k < n; ++k) {
    const Coordinate& c = coordinates[k];
    const std::string field = "coordinates[" + std::to_string(k) + "]";
    if (c.kind == Coordinate::Kind::kJointAngle) {
      Require(c.joint >= 0 && c.joint < n, field, "a joint between q1 and q" + std::to_string(n),
              "q" + std::to_string(c.joint + 1));
    }
    for (int j = 0; j < k; ++j) {
      Require(!(coords_[j].kind == c.kind && coords_[j].joint == c.joint), field,
              "each coordinate once", c.Name());
    }
    coords_[k] = c;
  }
}

IndexList CoordinateIndices(const OperationalCoordinates& coordinates,
                            const std::vector<std::string>& names, int count,
                            const std::string& field) {
  Require(static_cast<int>(names.size()) == count, field,
          std::to_string(count) + " controlled coordinates (one per active joint)", names.size());
  std::string known;
  for (const auto& name : coordinates.Names()) known += (known.empty() ? "" : ", ") + name;
  IndexList out(count);
  for (int k = 0; k < count; ++k) {
    const std::string at = field + "[" + std::to_string(k) + "]";
    out[k] = coordinates.IndexOf(Coordinate::Parse(names[k], at));
    Require(out[k] >= 0, at, "one of the operational coordinates (" + known + ")", names[k]);
    for (int j = 0; j < k; ++j) Require(names[j] != names[k], at, "each coordinate once", names[k]);
  }
  return out;
}

bool TwoLinkAngles(double L1, double L2, double x, double y, bool positive_elbow, Vector2& q) {
  const double cpsi = (x * x + y * y - L1 * L1 - L2 * L2) / (2 * L1 * L2);
  if (!(cpsi >= -1.0 && cpsi <= 1.0)) return false;
  const double psi = (positive_elbow ? 1.0 : -1.0) * std::acos(cpsi);
  q << std::atan2(y, x) - std::atan2(L2 * std::sin(psi), L1 + L2 * std::cos(psi)), psi;
  return true;
}

OperationalCoordinates OperationalCoordinates::Cartesian(const Model& model) {
  const int n = model.dof();
  std::vector<Coordinate> c = {Coordinate::TipX(), Coordinate::TipY()};
  if (n >= 3) c.push_back(Coordinate::TipAngle());
  for (int j = 0; static_cast<int>(c.size()) < n; ++j) c.push_back(Coordinate::Joint(j));
  return OperationalCoordinates(model, c);
}

OperationalCoordinates OperationalCoordinates::JointAngles(const Model& model) {
  std::vector<Coordinate> c;
  for (int j = 0; j < model.dof(); ++j) c.push_back(Coordinate::Joint(j));
  return OperationalCoordinates(model, c);
}

std::vector<std::string> OperationalCoordinates::Names() const {
  std::vector<std::string> names;
  for (int k = 0; k < size_; ++k) names.push_back(coords_[k].Name());
  return names;
}

int OperationalCoordinates::IndexOf(const Coordinate& c) const {
  for (int k = 0; k < size_; ++k) {
    if (coords_[k].kind == c.kind && coords_[k].joint == c.joint) return k;
  }
  return -1;
}

namespace {

// Fill's work for chains of N links (N = 0: n at run time). The same expressions whatever N, so
// a fixed length changes no result, only the loops' and sizes' overhead.
template <int N>
void FillCoordinates(int size, const Coordinate* coords, const double* cx, const double* sy,
                     const double* w, double th, const Eigen::Ref<const Vector>& q, Vector* p,
                     Matrix* J, Vector* jdot_qd) {
  const int n = N > 0 ? N : size;
  double tip_x = 0.0, tip_y = 0.0, drift_x = 0.0, drift_y = 0.0;
  for (int i = 0; i < n; ++i) {
    tip_x += cx[i];
    tip_y += sy[i];
    drift_x -= cx[i] * w[i] * w[i];
    drift_y -= sy[i] * w[i] * w[i];
  }
  if (p) p->resize(n);
  if (J) J->setZero(n, n);
  if (jdot_qd) jdot_qd->resize(n);
  for (int k = 0; k < n; ++k) {
    const Coordinate& c = coords[k];
    switch (c.kind) {
      case Coordinate::Kind::kTipX: {
        if (p) (*p)[k] = tip_x;
        if (J) {
          double acc = 0.0;
          for (int i = n - 1; i >= 0; --i) (*J)(k, i) = (acc -= sy[i]);
        }
        if (jdot_qd) (*jdot_qd)[k] = drift_x;
        break;
      }
      case Coordinate::Kind::kTipY: {
        if (p) (*p)[k] = tip_y;
        if (J) {
          double acc = 0.0;
          for (int i = n - 1; i >= 0; --i) (*J)(k, i) = (acc += cx[i]);
        }
        if (jdot_qd) (*jdot_qd)[k] = drift_y;
        break;
      }
      case Coordinate::Kind::kTipAngle:
        if (p) (*p)[k] = th;
        if (J) J->row(k).setOnes();
        if (jdot_qd) (*jdot_qd)[k] = 0.0;
        break;
      case Coordinate::Kind::kJointAngle:
        if (p) (*p)[k] = q[c.joint];
        if (J) (*J)(k, c.joint) = 1.0;
        if (jdot_qd) (*jdot_qd)[k] = 0.0;
        break;
    }
  }
}

// The absolute angles' sines and cosines and rates from q, q̇, then FillCoordinates<N>.
template <int N>
void EvaluateCoordinates(int size, const Coordinate* coords, const Vector& lengths,
                         const Eigen::Ref<const Vector>& q, const Eigen::Ref<const Vector>& qd,
                         Vector* p, Matrix* J, Vector* jdot_qd) {
  const int n = N > 0 ? N : size;
  double cx[kMaxJoints], sy[kMaxJoints], w[kMaxJoints], th = 0.0, om = 0.0;
  for (int i = 0; i < n; ++i) {
    th += q[i];
    om += qd[i];
    w[i] = om;
    double sn, c;
    FastSinCos(th, &sn, &c);
    cx[i] = lengths[i] * c;
    sy[i] = lengths[i] * sn;
  }
  FillCoordinates<N>(size, coords, cx, sy, w, th, q, p, J, jdot_qd);
}

}  // namespace

void OperationalCoordinates::Evaluate(const Eigen::Ref<const Vector>& q,
                                      const Eigen::Ref<const Vector>& qd, Vector* p, Matrix* J,
                                      Vector* jdot_qd) const {
  // Only angles and rates are needed; the model's lengths are copied in lengths_. Two links
  // (the paper's arm: every sample's law and record) at a fixed length.
  if (size_ == 2) {
    EvaluateCoordinates<2>(size_, coords_, lengths_, q, qd, p, J, jdot_qd);
  } else {
    EvaluateCoordinates<0>(size_, coords_, lengths_, q, qd, p, J, jdot_qd);
  }
}

void OperationalCoordinates::Evaluate(const LinkStates& s, const Eigen::Ref<const Vector>& q,
                                      Vector* p, Matrix* J, Vector* jdot_qd) const {
  const int n = size_;
  // Per link: L_i cos θ_i, L_i sin θ_i and ω_i; suffix sums give the tip Jacobian columns.
  double cx[kMaxJoints], sy[kMaxJoints];
  for (int i = 0; i < n; ++i) {
    cx[i] = lengths_[i] * s.cos_angle[i];
    sy[i] = lengths_[i] * s.sin_angle[i];
  }
  Fill(cx, sy, s.rate.data(), s.angle[n - 1], q, p, J, jdot_qd);
}

void OperationalCoordinates::Fill(const double* cx, const double* sy, const double* w, double th,
                                  const Eigen::Ref<const Vector>& q, Vector* p, Matrix* J,
                                  Vector* jdot_qd) const {
  FillCoordinates<0>(size_, coords_, cx, sy, w, th, q, p, J, jdot_qd);
}

Vector2 TipPosition(const Model& model, const Eigen::Ref<const Vector>& q) {
  Vector2 tip = Vector2::Zero();
  double th = 0.0;
  for (int i = 0; i < model.dof(); ++i) {
    th += q[i];
    tip += model.length(i) * Vector2(std::cos(th), std::sin(th));
  }
  return tip;
}

}  // namespace passivearm
