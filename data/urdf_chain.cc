// URDF -> SerialChainDescription with urdfdom. urdfdom reports parse errors through
// console_bridge; they are captured here and put into the exception instead of being printed.
#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <limits>
#include <mutex>
#include <sstream>
#include <stdexcept>

#include "data/serial_chain_io.h"

namespace adaptune {
namespace {

class CapturingHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level < console_bridge::CONSOLE_BRIDGE_LOG_WARN) return;
    if (!messages.empty()) messages += "; ";
    messages += text;
  }
  std::string messages;
};

std::string Num(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

Eigen::Matrix3d Rotation(const urdf::Rotation& r) {
  return Eigen::Quaterniond(r.w, r.x, r.y, r.z).normalized().toRotationMatrix();
}

Eigen::Vector3d Vector(const urdf::Vector3& v) { return {v.x, v.y, v.z}; }

// The link's <inertial> as standard parameters in the link frame (zero when absent).
InertialParameters LinkInertial(const urdf::Link& link, const std::string& src) {
  if (!link.inertial) return InertialParameters::Zero();
  const urdf::Inertial& in = *link.inertial;
  const std::string where = src + ": link '" + link.name + "' <inertial>";
  if (!(in.mass >= 0.0) || !std::isfinite(in.mass)) {
    throw std::invalid_argument(where + " <mass value=\"" + Num(in.mass) +
                                "\">; expected a finite mass >= 0 [kg]");
  }
  Eigen::Matrix3d Ic;
  Ic << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
  if (!Ic.allFinite()) {
    throw std::invalid_argument(where + " <inertia>: expected finite values [kg m^2]");
  }
  const InertialParameters at_com = InertialFromCom(in.mass, Eigen::Vector3d::Zero(), Ic);
  return TransformInertial(at_com, Rotation(in.origin.rotation), Vector(in.origin.position));
}

bool IsMovable(const urdf::Joint& j) {
  return j.type == urdf::Joint::REVOLUTE || j.type == urdf::Joint::CONTINUOUS ||
         j.type == urdf::Joint::PRISMATIC;
}

const char* TypeName(const urdf::Joint& j) {
  switch (j.type) {
    case urdf::Joint::REVOLUTE:
      return "revolute";
    case urdf::Joint::CONTINUOUS:
      return "continuous";
    case urdf::Joint::PRISMATIC:
      return "prismatic";
    case urdf::Joint::FLOATING:
      return "floating";
    case urdf::Joint::PLANAR:
      return "planar";
    case urdf::Joint::FIXED:
      return "fixed";
    default:
      return "unknown";
  }
}

// True when the subtree below `link` (inclusive) contains `name`.
bool Contains(const urdf::Link& link, const std::string& name) {
  if (link.name == name) return true;
  for (const auto& c : link.child_links)
    if (Contains(*c, name)) return true;
  return false;
}

// Name of a movable (or unsupported) joint in the subtree below `joint` (inclusive), or "".
std::string NonFixedIn(const urdf::ModelInterface& model, const urdf::Joint& joint) {
  if (joint.type != urdf::Joint::FIXED) return joint.name;
  const auto child = model.getLink(joint.child_link_name);
  for (const auto& j : child->child_joints) {
    const std::string found = NonFixedIn(model, *j);
    if (!found.empty()) return found;
  }
  return "";
}

SerialJoint MovableJoint(const urdf::Joint& j, const urdf::Link& child, const std::string& src) {
  const std::string where = src + ": joint '" + j.name + "'";
  SerialJoint out;
  out.name = j.name;
  out.link_name = child.name;
  out.type = j.type == urdf::Joint::PRISMATIC ? JointType::kPrismatic : JointType::kRevolute;
  out.rotation = Rotation(j.parent_to_joint_origin_transform.rotation);
  out.translation = Vector(j.parent_to_joint_origin_transform.position);
  out.axis = Vector(j.axis);
  if (!(out.axis.norm() > 1e-12)) {
    throw std::invalid_argument(where + " <axis xyz=\"" + Num(j.axis.x) + " " + Num(j.axis.y) +
                                " " + Num(j.axis.z) + "\">; expected a nonzero vector");
  }
  if (j.mimic) {
    throw std::invalid_argument(where + " <mimic joint=\"" + j.mimic->joint_name +
                                "\">; expected independent joints (mimic is not supported)");
  }
  if (j.limits) {
    const urdf::JointLimits& l = *j.limits;
    if (j.type != urdf::Joint::CONTINUOUS) {
      if (!(l.lower <= l.upper)) {
        throw std::invalid_argument(where + " <limit lower=\"" + Num(l.lower) + "\" upper=\"" +
                                    Num(l.upper) + "\">; expected lower <= upper");
      }
      out.limits.lower = l.lower;
      out.limits.upper = l.upper;
    }
    if (!(l.velocity > 0.0)) {
      throw std::invalid_argument(where + " <limit velocity=\"" + Num(l.velocity) +
                                  "\">; expected > 0 [rad/s or m/s]");
    }
    if (!(l.effort > 0.0)) {
      throw std::invalid_argument(where + " <limit effort=\"" + Num(l.effort) +
                                  "\">; expected > 0 [N m or N]");
    }
    out.limits.velocity = l.velocity;
    out.limits.effort = l.effort;
  }
  if (j.dynamics) {
    if (!(j.dynamics->damping >= 0.0) || !(j.dynamics->friction >= 0.0)) {
      throw std::invalid_argument(where + " <dynamics damping=\"" + Num(j.dynamics->damping) +
                                  "\" friction=\"" + Num(j.dynamics->friction) +
                                  "\">; expected both >= 0");
    }
    out.viscous = j.dynamics->damping;
    out.coulomb = j.dynamics->friction;
  }
  out.inertial = LinkInertial(child, src);
  return out;
}

}  // namespace

SerialChainDescription ParseUrdfChain(const std::string& xml, const std::string& src,
                                      const UrdfChainOptions& options) {
  urdf::ModelInterfaceSharedPtr model;
  {
    static std::mutex mutex;
    const std::lock_guard<std::mutex> lock(mutex);
    CapturingHandler handler;
    console_bridge::useOutputHandler(&handler);
    model = urdf::parseURDF(xml);
    console_bridge::restorePreviousOutputHandler();
    if (!model) {
      throw std::invalid_argument(src + ": not a valid URDF robot (urdfdom: " +
                                  (handler.messages.empty() ? "no details" : handler.messages) +
                                  ")");
    }
  }
  const urdf::LinkConstSharedPtr root = model->getRoot();
  if (!options.tip_link.empty() && !model->getLink(options.tip_link)) {
    throw std::invalid_argument(src + ": tip_link = '" + options.tip_link +
                                "'; expected the name of a <link> of robot '" + model->getName() +
                                "'");
  }
  SerialChainBuilder builder(model->getName(), src, root->name);
  builder.SetGravity(options.gravity);

  // Folds a side branch at pose (R, t) of the current frame, every joint in it at its q = 0 pose
  // (fixed branches, and moving joints beyond the tip with lock_beyond_tip).
  std::function<void(const urdf::Link&, const Eigen::Matrix3d&, const Eigen::Vector3d&)> fold =
      [&](const urdf::Link& link, const Eigen::Matrix3d& R, const Eigen::Vector3d& t) {
        builder.AddBody(R, t, LinkInertial(link, src));
        for (const auto& j : link.child_joints) {
          const auto& o = j->parent_to_joint_origin_transform;
          fold(*model->getLink(j->child_link_name), R * Rotation(o.rotation),
               t + R * Vector(o.position));
        }
      };

  urdf::LinkConstSharedPtr link = root;
  while (link) {
    // Pick the joint the chain continues through; fold the others (fixed branches).
    urdf::JointSharedPtr next;
    std::vector<urdf::JointSharedPtr> with_motion;
    for (const auto& j : link->child_joints)
      if (!NonFixedIn(*model, *j).empty()) with_motion.push_back(j);
    if (with_motion.size() > 1) {
      throw std::invalid_argument(
          src + ": link '" + link->name + "' branches into joints '" + with_motion[0]->name +
          "' and '" + with_motion[1]->name +
          "', both leading to moving joints; expected a serial chain (remove the branch)");
    }
    if (!with_motion.empty()) {
      next = with_motion[0];
    } else if (!options.tip_link.empty()) {
      for (const auto& j : link->child_joints)
        if (Contains(*model->getLink(j->child_link_name), options.tip_link)) next = j;
    } else if (link->child_joints.size() == 1) {
      next = link->child_joints[0];
    }
    if (link->name == options.tip_link && !with_motion.empty() && !options.lock_beyond_tip) {
      throw std::invalid_argument(src + ": tip_link = '" + options.tip_link +
                                  "'; expected the end of the chain, but joint '" +
                                  NonFixedIn(*model, *with_motion[0]) +
                                  "' moves beyond it (lock_beyond_tip locks it at q = 0)");
    }
    if (link->name == options.tip_link) next = nullptr;
    for (const auto& j : link->child_joints) {
      if (j == next) continue;
      const auto& o = j->parent_to_joint_origin_transform;
      fold(*model->getLink(j->child_link_name), Rotation(o.rotation), Vector(o.position));
    }
    if (!next) break;
    const urdf::LinkConstSharedPtr child = model->getLink(next->child_link_name);
    if (IsMovable(*next)) {
      builder.AddJoint(MovableJoint(*next, *child, src));
    } else if (next->type == urdf::Joint::FIXED) {
      const auto& o = next->parent_to_joint_origin_transform;
      builder.AddFixed(Rotation(o.rotation), Vector(o.position), LinkInertial(*child, src));
    } else {
      throw std::invalid_argument(src + ": joint '" + next->name + "' type=\"" + TypeName(*next) +
                                  "\"; expected revolute, continuous, prismatic or fixed");
    }
    link = child;
  }
  return builder.Finish();
}

SerialChainDescription LoadUrdfChain(const std::string& path, const UrdfChainOptions& options) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot read the URDF file");
  std::stringstream ss;
  ss << in.rdbuf();
  return ParseUrdfChain(ss.str(), path, options);
}

}  // namespace adaptune
