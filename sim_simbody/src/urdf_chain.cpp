#include "purkinje/sim/urdf_chain.hpp"

#include <cmath>
#include <fstream>
#include <initializer_list>
#include <sstream>

#include <Simbody.h>
#include <urdf_parser/urdf_parser.h>

namespace purkinje::sim {
namespace {

using SimTK::Mat33;
using SimTK::Rotation;
using SimTK::Transform;
using SimTK::Vec3;

[[noreturn]] void fail(const std::string& path, const std::string& what) {
  throw UrdfError(path + ": " + what);
}

// The offset of the first byte that breaks UTF-8 (RFC 3629), or npos. TinyXML, under
// urdfdom, skips a multi-byte character by its lead byte alone, so one cut short at the end
// of the text makes it read past the buffer (found by fuzz_urdf).
std::size_t first_invalid_utf8(const std::string& text) {
  const auto* b = reinterpret_cast<const unsigned char*>(text.data());
  const std::size_t n = text.size();
  for (std::size_t i = 0; i < n;) {
    const unsigned c = b[i];
    // Length from the lead byte; the second byte's range excludes overlong forms, surrogates
    // and code points past U+10FFFF (later bytes are 80..BF).
    const std::size_t len = c < 0x80 ? 1 : c < 0xC2 ? 0 : c < 0xE0 ? 2 : c < 0xF0 ? 3 : c < 0xF5 ? 4 : 0;
    const unsigned lo = c == 0xE0 ? 0xA0 : c == 0xF0 ? 0x90 : 0x80;
    const unsigned hi = c == 0xED ? 0x9F : c == 0xF4 ? 0x8F : 0xBF;
    if (len == 0 || len > n - i) return i;
    for (std::size_t k = 1; k < len; ++k) {
      const unsigned t = b[i + k];
      if (k == 1 ? (t < lo || t > hi) : (t < 0x80 || t > 0xBF)) return i;
    }
    i += len;
  }
  return std::string::npos;
}

// urdfdom refuses the numbers it cannot read (nan, 1e999); this stands behind it for any it lets through.
bool finite(std::initializer_list<double> xs) {
  for (double x : xs)
    if (!std::isfinite(x)) return false;
  return true;
}

bool finite(const urdf::Pose& pose) {
  const urdf::Vector3& p = pose.position;
  const urdf::Rotation& r = pose.rotation;
  return finite({p.x, p.y, p.z, r.x, r.y, r.z, r.w});
}

Transform to_transform(const urdf::Pose& pose) {
  const urdf::Rotation& r = pose.rotation;
  const Rotation rotation(SimTK::Quaternion(r.w, r.x, r.y, r.z));
  return Transform(rotation, Vec3(pose.position.x, pose.position.y, pose.position.z));
}

// URDF rpy: fixed-axis X, then Y, then Z.
std::array<double, 3> to_rpy(const Rotation& rotation) {
  const Vec3 a = rotation.convertThreeAxesRotationToThreeAngles(
      SimTK::SpaceRotationSequence, SimTK::XAxis, SimTK::YAxis, SimTK::ZAxis);
  return {a[0], a[1], a[2]};
}

// Mass, first moment and inertia about the frame origin: the sums lumping needs.
struct MassSum {
  double mass_kg = 0.0;
  Vec3 first_moment_kgm{0.0};
  Mat33 inertia_origin_kgm2{0.0};
};

Mat33 point_inertia(double mass_kg, const Vec3& p) {
  return mass_kg * (SimTK::dot(p, p) * Mat33(1.0) - p * ~p);
}

void add_link(const std::string& path, const urdf::Link& link, const Transform& X_FL, MassSum& sum) {
  if (!link.inertial) return;
  const urdf::Inertial& in = *link.inertial;
  if (!finite({in.mass, in.ixx, in.ixy, in.ixz, in.iyy, in.iyz, in.izz}) || !finite(in.origin)) {
    fail(path, "link '" + link.name + "': <inertial> (<mass>, <inertia>, <origin>) must hold finite numbers");
  }
  if (!(in.mass > 0.0)) {
    fail(path, "link '" + link.name + "': <inertial><mass value> must be > 0 kg, got " +
                   std::to_string(in.mass));
  }
  const Transform X_FI = X_FL * to_transform(in.origin);
  Mat33 inertia_I(in.ixx, in.ixy, in.ixz,
                  in.ixy, in.iyy, in.iyz,
                  in.ixz, in.iyz, in.izz);
  const Mat33 R = X_FI.R().asMat33();
  const Vec3 com = X_FI.p();
  sum.mass_kg += in.mass;
  sum.first_moment_kgm += in.mass * com;
  sum.inertia_origin_kgm2 += R * inertia_I * ~R + point_inertia(in.mass, com);
}

// Lumps `link` and every link welded below it; returns the deepest welded frame seen.
void lump_fixed_subtree(const std::string& path, const urdf::Link& link, const Transform& X_FL,
                        int depth, MassSum& sum, int& deepest, Transform& X_F_deepest) {
  add_link(path, link, X_FL, sum);
  if (depth > deepest) {
    deepest = depth;
    X_F_deepest = X_FL;
  }
  for (const auto& joint : link.child_joints) {
    if (joint->type != urdf::Joint::FIXED) continue;
    for (const auto& child : link.child_links) {
      if (child->name != joint->child_link_name) continue;
      lump_fixed_subtree(path, *child, X_FL * to_transform(joint->parent_to_joint_origin_transform),
                         depth + 1, sum, deepest, X_F_deepest);
    }
  }
}

Inertial to_inertial(const MassSum& sum) {
  Inertial out;
  out.mass_kg = sum.mass_kg;
  const Vec3 com = sum.first_moment_kgm / sum.mass_kg;
  const Mat33 I = sum.inertia_origin_kgm2 - point_inertia(sum.mass_kg, com);
  out.com_m = {com[0], com[1], com[2]};
  out.inertia_com_kgm2 = {I(0, 0), I(1, 1), I(2, 2), I(0, 1), I(0, 2), I(1, 2)};
  return out;
}

// Pose of `link` in `ancestor` when only fixed joints lie between them.
bool welded_pose(const urdf::ModelInterface& model, const std::string& ancestor,
                 const std::string& link, Transform& X_AL) {
  X_AL = Transform();
  std::string name = link;
  while (name != ancestor) {
    const auto l = model.getLink(name);
    if (!l || !l->parent_joint || l->parent_joint->type != urdf::Joint::FIXED) return false;
    X_AL = to_transform(l->parent_joint->parent_to_joint_origin_transform) * X_AL;
    name = l->parent_joint->parent_link_name;
  }
  return true;
}

urdf::ModelInterfaceSharedPtr read_urdf_model(const std::string& urdf_path) {
  std::ifstream file(urdf_path);
  if (!file) fail(urdf_path, "cannot open the file");
  std::stringstream read;
  read << file.rdbuf();
  const std::string text = read.str();
  if (const std::size_t bad = first_invalid_utf8(text); bad != std::string::npos)
    fail(urdf_path, "not UTF-8 text: byte " + std::to_string(bad) + " starts no valid UTF-8 character (a URDF is UTF-8 XML)");
  urdf::ModelInterfaceSharedPtr model;
  try {
    model = urdf::parseURDF(text);
  } catch (const std::exception& e) {
    fail(urdf_path, std::string("not a valid URDF: ") + e.what());
  }
  if (!model) {
    fail(urdf_path, "not a valid URDF (malformed XML, or an element urdfdom rejects: its "
                    "console message above names it)");
  }
  return model;
}

const char* joint_type_name(int type) {
  switch (type) {
    case urdf::Joint::CONTINUOUS: return "continuous";
    case urdf::Joint::PRISMATIC: return "prismatic";
    case urdf::Joint::FLOATING: return "floating";
    case urdf::Joint::PLANAR: return "planar";
    case urdf::Joint::FIXED: return "fixed";
    case urdf::Joint::REVOLUTE: return "revolute";
    default: return "unknown";
  }
}

}  // namespace

std::vector<std::string> chain_joints_between(const std::string& urdf_path, const std::string& base_link,
                                              const std::string& tip_link) {
  const urdf::ModelInterfaceSharedPtr model = read_urdf_model(urdf_path);
  for (const std::string* name : {&base_link, &tip_link})
    if (!model->getLink(*name)) fail(urdf_path, "link '" + *name + "' is not a <link> of the URDF");
  // Up from the tip: a tree gives one path, which must meet the base.
  std::vector<urdf::LinkSharedPtr> all_links;
  std::vector<urdf::JointSharedPtr> path;
  std::size_t links = 0;
  model->getLinks(all_links);
  for (auto link = model->getLink(tip_link); link->name != base_link;) {
    if (!link->parent_joint || ++links > all_links.size())  // the root passed (or a cycle urdfdom let through)
      fail(urdf_path, "tip link '" + tip_link + "' is not below base link '" + base_link +
                          "' (expected base as an ancestor of tip)");
    path.push_back(link->parent_joint);
    link = model->getLink(link->parent_joint->parent_link_name);
  }
  std::vector<std::string> joints;
  for (auto it = path.rbegin(); it != path.rend(); ++it) {
    const urdf::Joint& joint = **it;
    if (joint.type == urdf::Joint::FIXED) continue;
    if (joint.type != urdf::Joint::REVOLUTE)
      fail(urdf_path, "joint '" + joint.name + "': type \"" + joint_type_name(joint.type) +
                          "\" cannot be bounded, expected \"revolute\" with <limit lower upper>");
    // A moving joint off the path hangs mass the chain would not carry.
    const auto parent = model->getLink(joint.parent_link_name);
    for (const auto& other : parent->child_joints)
      if (other->type != urdf::Joint::FIXED && other->name != joint.name)
        fail(urdf_path, "link '" + parent->name + "': a branch between base and tip (moving joints '" + joint.name +
                            "' and '" + other->name + "'), expected one serial chain");
    joints.push_back(joint.name);
  }
  if (joints.empty())
    fail(urdf_path, "no moving joint between base link '" + base_link + "' and tip link '" + tip_link + "'");
  return joints;
}

Chain load_urdf_chain(const std::string& urdf_path, const std::string& base_link,
                      const std::vector<std::string>& joint_names) {
  const urdf::ModelInterfaceSharedPtr model = read_urdf_model(urdf_path);
  if (!model->getLink(base_link)) fail(urdf_path, "base link '" + base_link + "' is not a <link>");
  if (joint_names.empty()) fail(urdf_path, "no joints requested");

  Chain chain;
  chain.base_link = base_link;
  std::string previous_link = base_link;
  for (const std::string& joint_name : joint_names) {
    const auto joint = model->getJoint(joint_name);
    if (!joint) fail(urdf_path, "joint '" + joint_name + "' not found (no <joint name=\"" + joint_name + "\">)");
    if (joint->type != urdf::Joint::REVOLUTE) {
      fail(urdf_path, "joint '" + joint_name + "': type must be \"revolute\" (a limited hinge)");
    }
    Transform X_PF;  // previous moving link -> this joint's parent link
    if (!welded_pose(*model, previous_link, joint->parent_link_name, X_PF)) {
      fail(urdf_path, "joint '" + joint_name + "': chain broken, its <parent link=\"" +
                          joint->parent_link_name + "\"> is not '" + previous_link +
                          "' or welded to it by fixed joints");
    }
    if (!finite(joint->parent_to_joint_origin_transform)) {
      fail(urdf_path, "joint '" + joint_name + "': <origin xyz rpy> must hold finite numbers");
    }
    const urdf::Vector3& a = joint->axis;
    const double norm = std::sqrt(a.x * a.x + a.y * a.y + a.z * a.z);
    if (std::abs(norm - 1.0) > 1e-6) {
      fail(urdf_path, "joint '" + joint_name + "': <axis xyz> must be a unit vector, its norm is " +
                          std::to_string(norm));
    }
    if (!joint->limits) fail(urdf_path, "joint '" + joint_name + "': <limit> missing");
    const urdf::JointLimits& limit = *joint->limits;
    if (!finite({limit.lower, limit.upper, limit.effort, limit.velocity}) ||
        (joint->dynamics && !finite({joint->dynamics->damping, joint->dynamics->friction}))) {
      fail(urdf_path, "joint '" + joint_name + "': <limit> and <dynamics> must hold finite numbers");
    }
    if (limit.velocity < 0.0) {
      fail(urdf_path, "joint '" + joint_name + "': <limit velocity> must be >= 0 rad/s, got " +
                          std::to_string(limit.velocity));
    }
    if (!(joint->limits->effort > 0.0)) {
      fail(urdf_path, "joint '" + joint_name + "': <limit effort> must be > 0 N m");
    }
    if (!(joint->limits->lower < joint->limits->upper)) {
      fail(urdf_path, "joint '" + joint_name + "': <limit lower> must be below upper");
    }

    ChainJoint cj;
    cj.name = joint_name;
    cj.child_link = joint->child_link_name;
    const Transform X_PJ = X_PF * to_transform(joint->parent_to_joint_origin_transform);
    cj.origin_xyz_m = {X_PJ.p()[0], X_PJ.p()[1], X_PJ.p()[2]};
    cj.origin_rpy_rad = to_rpy(X_PJ.R());
    cj.axis = {a.x, a.y, a.z};
    cj.lower_rad = joint->limits->lower;
    cj.upper_rad = joint->limits->upper;
    cj.effort_nm = joint->limits->effort;
    cj.velocity_rad_s = joint->limits->velocity;
    if (joint->dynamics) {
      cj.damping_nms_per_rad = joint->dynamics->damping;
      cj.friction_nm = joint->dynamics->friction;
    }

    const auto child = model->getLink(cj.child_link);
    if (!child) fail(urdf_path, "joint '" + joint_name + "': <child link> '" + cj.child_link + "' missing");
    MassSum sum;
    int deepest = -1;
    Transform X_tool;
    lump_fixed_subtree(urdf_path, *child, Transform(), 0, sum, deepest, X_tool);
    if (!(sum.mass_kg > 0.0)) {
      fail(urdf_path, "link '" + cj.child_link + "': no <inertial><mass>; a moving link needs mass > 0 kg");
    }
    cj.lumped = to_inertial(sum);
    chain.tool_offset_m = {X_tool.p()[0], X_tool.p()[1], X_tool.p()[2]};
    const Inertial& L = cj.lumped;
    const auto& I = L.inertia_com_kgm2;
    if (!finite({L.com_m[0], L.com_m[1], L.com_m[2], I[0], I[1], I[2], I[3], I[4], I[5], chain.tool_offset_m[0],
                 chain.tool_offset_m[1], chain.tool_offset_m[2], X_PF.p()[0], X_PF.p()[1], X_PF.p()[2]})) {
      fail(urdf_path, "joint '" + joint_name + "': a fixed <joint> welded to its links has a non-finite <origin>");
    }
    chain.joints.push_back(std::move(cj));
    previous_link = chain.joints.back().child_link;
  }
  return chain;
}

}  // namespace purkinje::sim
