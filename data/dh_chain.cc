// Modified (Craig) DH table in YAML -> SerialChainDescription. Format: docs/serial_chain.md.
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "data/serial_chain_io.h"
#include "data/yaml_reader.h"

namespace adaptune {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double Required(const Field& parent, const std::string& key) {
  const Field f = parent[key];
  if (!f.IsDefined()) f.Fail("a number (required)");
  return f.AsDouble();
}

Eigen::Vector3d Vector3(const Field& f, const std::string& unit) {
  const std::vector<double> v = f.AsDoubles();
  if (v.size() != 3) f.Fail("3 numbers [" + unit + "]");
  return {v[0], v[1], v[2]};
}

InertialParameters ReadInertial(const Field& f) {
  if (!f.IsDefined()) return InertialParameters::Zero();
  f.CheckKeys({"mass_kg", "com_m", "inertia_kg_m2"});
  const double m = Required(f, "mass_kg");
  if (!(m >= 0.0)) f["mass_kg"].Fail(">= 0 [kg]");
  const Eigen::Vector3d c =
      f["com_m"].IsDefined() ? Vector3(f["com_m"], "m") : Eigen::Vector3d::Zero();
  Eigen::Matrix3d Ic = Eigen::Matrix3d::Zero();
  const Field fi = f["inertia_kg_m2"];
  if (fi.IsDefined()) {
    const std::vector<double> v = fi.AsDoubles();
    if (v.size() != 6) fi.Fail("6 numbers [Ixx, Ixy, Ixz, Iyy, Iyz, Izz] about the centre of mass");
    Ic << v[0], v[1], v[2], v[1], v[3], v[4], v[2], v[4], v[5];
  }
  return InertialFromCom(m, c, Ic);
}

}  // namespace

SerialChainDescription ParseDhChain(const std::string& yaml, const std::string& src) {
  const Field root = LoadYamlText(yaml, src, {});
  root.CheckKeys({"name", "convention", "base_link", "gravity_m_s2", "joints"});
  const Field convention = root["convention"];
  if (convention.AsString() != "modified_dh") {
    convention.Fail("modified_dh (Craig: Rot_x(alpha) Trans_x(a) Rot_z(theta) Trans_z(d))");
  }
  SerialChainBuilder builder(root.String("name", "robot"), src, root.String("base_link", "base"));
  if (root["gravity_m_s2"].IsDefined()) builder.SetGravity(Vector3(root["gravity_m_s2"], "m/s^2"));
  const Field joints = root["joints"];
  if (!joints.IsSequence() || joints.Size() == 0) joints.Fail("a list of DH rows");
  for (std::size_t i = 0; i < joints.Size(); ++i) {
    const Field row = joints.At(i);
    row.CheckKeys({"name", "link", "type", "a_m", "alpha_rad", "d_m", "theta_rad", "limits",
                   "friction", "inertial"});
    const Field type_field = row["type"];
    const std::string type = type_field.AsString();
    if (type != "revolute" && type != "prismatic" && type != "fixed") {
      type_field.Fail("revolute, prismatic or fixed");
    }
    SerialJoint j;
    j.name = row["name"].AsString();
    j.link_name = row.String("link", j.name + "_link");
    j.type = type == "prismatic" ? JointType::kPrismatic : JointType::kRevolute;
    SetModifiedDh(Required(row, "a_m"), Required(row, "alpha_rad"), Required(row, "d_m"),
                  row.Double("theta_rad", 0.0), &j);
    const InertialParameters inertial = ReadInertial(row["inertial"]);
    if (type == "fixed") {
      if (row["limits"].IsDefined()) row["limits"].FailMessage("a fixed row has no limits");
      if (row["friction"].IsDefined()) row["friction"].FailMessage("a fixed row has no friction");
      builder.AddFixed(j.rotation, j.translation, inertial);
      continue;
    }
    const Field lim = row["limits"];
    if (lim.IsDefined()) {
      lim.CheckKeys({"lower", "upper", "velocity", "acceleration", "effort"});
      j.limits.lower = lim.Double("lower", -kInf);
      j.limits.upper = lim.Double("upper", kInf);
      if (!(j.limits.lower <= j.limits.upper)) {
        lim["upper"].Fail(">= limits.lower = " + lim["lower"].ValueText());
      }
      for (const char* key : {"velocity", "acceleration", "effort"}) {
        const double v = lim.Double(key, kInf);
        if (!(v > 0.0)) lim[key].Fail("> 0 (SI units of the joint)");
      }
      j.limits.velocity = lim.Double("velocity", kInf);
      j.limits.acceleration = lim.Double("acceleration", kInf);
      j.limits.effort = lim.Double("effort", kInf);
    }
    const Field fr = row["friction"];
    if (fr.IsDefined()) {
      fr.CheckKeys({"viscous", "coulomb"});
      j.viscous = fr.Double("viscous", 0.0);
      j.coulomb = fr.Double("coulomb", 0.0);
      if (!(j.viscous >= 0.0)) fr["viscous"].Fail(">= 0");
      if (!(j.coulomb >= 0.0)) fr["coulomb"].Fail(">= 0");
    }
    j.inertial = inertial;
    builder.AddJoint(std::move(j));
  }
  return builder.Finish();
}

SerialChainDescription LoadDhChain(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot read the DH YAML file");
  std::stringstream ss;
  ss << in.rdbuf();
  return ParseDhChain(ss.str(), path);
}

}  // namespace adaptune
