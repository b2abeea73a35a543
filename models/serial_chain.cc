#include "models/serial_chain.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace adaptune {
namespace {

std::string Vec(const Eigen::Vector3d& v) { return FormatValues({v[0], v[1], v[2]}); }

std::string Num(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

}  // namespace

const char* JointTypeName(JointType type) {
  return type == JointType::kPrismatic ? "prismatic" : "revolute";
}

InertialParameters InertialFromCom(double mass, const Eigen::Vector3d& com,
                                   const Eigen::Matrix3d& inertia_com) {
  const Eigen::Matrix3d cx = serial_detail::Skew<double>(com);
  const Eigen::Matrix3d I = inertia_com - mass * cx * cx;
  InertialParameters p;
  p << mass, mass * com[0], mass * com[1], mass * com[2], I(0, 0), I(0, 1), I(0, 2), I(1, 1),
      I(1, 2), I(2, 2);
  return p;
}

InertialParameters TransformInertial(const InertialParameters& in_b,
                                     const Eigen::Matrix3d& rotation,
                                     const Eigen::Vector3d& translation) {
  const double m = in_b[0];
  const Eigen::Vector3d h = rotation * Eigen::Vector3d(in_b[1], in_b[2], in_b[3]);
  Eigen::Matrix3d I_b;
  I_b << in_b[4], in_b[5], in_b[6], in_b[5], in_b[7], in_b[8], in_b[6], in_b[8], in_b[9];
  const Eigen::Matrix3d tx = serial_detail::Skew<double>(translation);
  const Eigen::Matrix3d hx = serial_detail::Skew<double>(h);
  const Eigen::Matrix3d I = rotation * I_b * rotation.transpose() - tx * hx - hx * tx - m * tx * tx;
  const Eigen::Vector3d h_a = h + m * translation;
  InertialParameters p;
  p << m, h_a[0], h_a[1], h_a[2], I(0, 0), I(0, 1), I(0, 2), I(1, 1), I(1, 2), I(2, 2);
  return p;
}

void SetModifiedDh(double a_m, double alpha_rad, double d_m, double theta_rad, SerialJoint* joint) {
  const double ca = std::cos(alpha_rad), sa = std::sin(alpha_rad);
  const double ct = std::cos(theta_rad), st = std::sin(theta_rad);
  Eigen::Matrix3d Rx, Rz;
  Rx << 1, 0, 0, 0, ca, -sa, 0, sa, ca;
  Rz << ct, -st, 0, st, ct, 0, 0, 0, 1;
  joint->rotation = Rx * Rz;
  joint->translation = Eigen::Vector3d(a_m, -sa * d_m, ca * d_m);
  joint->axis = Eigen::Vector3d::UnitZ();
}

SerialChainBuilder::SerialChainBuilder(std::string name, std::string source,
                                       std::string base_link) {
  description_.name = std::move(name);
  description_.source = std::move(source);
  description_.base_link = std::move(base_link);
}

void SerialChainBuilder::AddFixed(const Eigen::Matrix3d& rotation,
                                  const Eigen::Vector3d& translation,
                                  const InertialParameters& inertial) {
  offset_translation_ += offset_rotation_ * translation;
  offset_rotation_ = offset_rotation_ * rotation;
  AddBody(Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), inertial);
}

void SerialChainBuilder::AddBody(const Eigen::Matrix3d& rotation,
                                 const Eigen::Vector3d& translation,
                                 const InertialParameters& inertial) {
  if (description_.joints.empty()) return;  // on the fixed base: no effect on the dynamics
  description_.joints.back().inertial += TransformInertial(
      inertial, offset_rotation_ * rotation, offset_translation_ + offset_rotation_ * translation);
}

void SerialChainBuilder::AddJoint(SerialJoint joint) {
  joint.translation = offset_translation_ + offset_rotation_ * joint.translation;
  joint.rotation = offset_rotation_ * joint.rotation;
  description_.joints.push_back(std::move(joint));
  offset_rotation_.setIdentity();
  offset_translation_.setZero();
}

SerialChainDescription SerialChainBuilder::Finish() const {
  SerialChainDescription d = description_;
  d.tip_rotation = offset_rotation_;
  d.tip_translation = offset_translation_;
  return d;
}

SerialChain::SerialChain(SerialChainDescription description)
    : description_(std::move(description)) {
  const std::string src = description_.source.empty() ? "serial chain" : description_.source;
  n_ = static_cast<int>(description_.joints.size());
  if (n_ == 0) {
    throw std::invalid_argument(src +
                                ": joints = []; expected at least one revolute or prismatic "
                                "joint");
  }
  auto check_rotation = [&](const Eigen::Matrix3d& R, const std::string& field) {
    const double err = (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
    if (!(err <= 1e-9) || !(R.determinant() > 0.0)) {
      throw std::invalid_argument(src + ": " + field +
                                  " is not a rotation (|R^T R - I| = " + Num(err) + ", det " +
                                  Num(R.determinant()) + "); expected orthonormal with det +1");
    }
  };
  for (int i = 0; i < n_; ++i) {
    SerialJoint& j = description_.joints[i];
    const std::string field = "joints[" + std::to_string(i) + "] (" + j.name + ")";
    const double len = j.axis.norm();
    if (!(len > 1e-12) || !j.axis.allFinite()) {
      throw std::invalid_argument(src + ": " + field + ".axis = " + Vec(j.axis) +
                                  "; expected a finite nonzero vector");
    }
    j.axis /= len;
    if (!j.translation.allFinite()) {
      throw std::invalid_argument(src + ": " + field + ".translation = " + Vec(j.translation) +
                                  "; expected finite values [m]");
    }
    check_rotation(j.rotation, field + ".rotation");
    const JointLimits& l = j.limits;
    if (std::isnan(l.lower) || std::isnan(l.upper) || l.lower > l.upper) {
      throw std::invalid_argument(src + ": " + field + ".limits.lower = " + Num(l.lower) +
                                  ", upper = " + Num(l.upper) + "; expected lower <= upper");
    }
    const std::pair<const char*, double> positive[] = {
        {"velocity", l.velocity}, {"acceleration", l.acceleration}, {"effort", l.effort}};
    for (const auto& [name, value] : positive) {
      if (!(value > 0.0)) {
        throw std::invalid_argument(src + ": " + field + ".limits." + name + " = " + Num(value) +
                                    "; expected > 0 (infinity when not limited)");
      }
    }
    if (!j.inertial.allFinite()) {
      throw std::invalid_argument(src + ": " + field +
                                  ".inertial has a non-finite entry; "
                                  "expected finite values");
    }
    Geometry g;
    g.rotation_t = j.rotation.transpose();
    g.rotation_axis_parent = j.rotation * j.axis;
    g.translation = j.translation;
    g.axis = j.axis;
    g.prismatic = j.type == JointType::kPrismatic;
    g.axis_is_z = j.axis == Eigen::Vector3d::UnitZ();
    geometry_.push_back(g);
  }
  check_rotation(description_.tip_rotation, "tip_rotation");
  if (!description_.gravity.allFinite()) {
    throw std::invalid_argument(src + ": gravity = " + Vec(description_.gravity) +
                                "; expected finite values [m/s^2]");
  }
}

ParameterList SerialChain::Parameters() const {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  static const char* const kNames[10] = {"m",   "mcx", "mcy", "mcz", "Ixx",
                                         "Ixy", "Ixz", "Iyy", "Iyz", "Izz"};
  static const char* const kUnits[10] = {"kg",     "kg m",   "kg m",   "kg m",   "kg m^2",
                                         "kg m^2", "kg m^2", "kg m^2", "kg m^2", "kg m^2"};
  static const char* const kWhat[10] = {
      "mass",
      "first moment m c_x (centre of mass times mass), link frame",
      "first moment m c_y, link frame",
      "first moment m c_z, link frame",
      "inertia about the link origin, xx",
      "inertia about the link origin, xy",
      "inertia about the link origin, xz",
      "inertia about the link origin, yy",
      "inertia about the link origin, yz",
      "inertia about the link origin, zz"};
  ParameterList list;
  list.reserve(NumParameters());
  for (int j = 0; j < n_; ++j) {
    const SerialJoint& joint = description_.joints[j];
    const std::string id = std::to_string(j + 1);
    for (int k = 0; k < 10; ++k) {
      list.push_back({std::string(kNames[k]) + "_" + id, kUnits[k], joint.inertial[k],
                      k == 0 ? 0.0 : -kInf, kInf,
                      std::string(kWhat[k]) + " of " + joint.link_name});
    }
  }
  for (int j = 0; j < n_; ++j) {
    const SerialJoint& joint = description_.joints[j];
    const bool prismatic = joint.type == JointType::kPrismatic;
    const std::string id = std::to_string(j + 1);
    const std::string force = prismatic ? "N" : "N m";
    list.push_back({"fv_" + id, prismatic ? "N s/m" : "N m s/rad", joint.viscous, 0.0, kInf,
                    "viscous friction of " + joint.name});
    list.push_back(
        {"fc_" + id, force, joint.coulomb, 0.0, kInf, "Coulomb friction of " + joint.name});
    list.push_back({"fo_" + id, force, 0.0, -kInf, kInf, "torque offset of " + joint.name});
  }
  return list;
}

Eigen::VectorXd SerialChain::NominalParameters() const {
  const ParameterList list = Parameters();
  Eigen::VectorXd p(list.size());
  for (std::size_t i = 0; i < list.size(); ++i) p[i] = list[i].nominal;
  return p;
}

}  // namespace adaptune
