#include "purkinje/sim/urdf_chain.hpp"

#include <gtest/gtest.h>

#include "test_urdf.hpp"

#if defined(__SANITIZE_ADDRESS__)
#include <sanitizer/lsan_interface.h>
#endif

namespace purkinje::sim {
namespace {

using test::write_urdf;

const std::vector<std::string> kLeftArm = {"left_s0", "left_s1", "left_e0", "left_e1",
                                           "left_w0", "left_w1", "left_w2"};

TEST(UrdfChain, LoadsBaxterLeftArmWithItsLimits) {
  const Chain chain = load_urdf_chain(PURKINJE_BAXTER_URDF, "left_arm_mount", kLeftArm);
  ASSERT_EQ(chain.joints.size(), 7u);
  // <limit effort> of baxter.urdf, joint by joint.
  const double effort_nm[] = {50, 100, 50, 50, 15, 15, 15};
  for (std::size_t j = 0; j < 7; ++j) {
    EXPECT_EQ(chain.joints[j].name, kLeftArm[j]);
    EXPECT_DOUBLE_EQ(chain.joints[j].effort_nm, effort_nm[j]);
    EXPECT_DOUBLE_EQ(chain.joints[j].damping_nms_per_rad, 0.7);
  }
  EXPECT_DOUBLE_EQ(chain.joints[1].lower_rad, -2.147);
  EXPECT_DOUBLE_EQ(chain.joints[1].upper_rad, 1.047);
  EXPECT_DOUBLE_EQ(chain.joints[1].origin_rpy_rad[0], -1.57079632679);
}

TEST(UrdfChain, LumpsWeldedLinksIntoTheWrist) {
  const Chain chain = load_urdf_chain(PURKINJE_BAXTER_URDF, "left_arm_mount", kLeftArm);
  const Inertial& w = chain.joints.back().lumped;
  // left_wrist 0.35093 + left_hand 0.19125 + six 0.0001 kg frames (camera, axis, range,
  // accelerometer, gripper_base, gripper).
  EXPECT_NEAR(w.mass_kg, 0.35093 + 0.19125 + 6 * 0.0001, 1e-12);
  // COM: the two real masses' mean; the hand sits 0.11355 m up the wrist's z. The six
  // 0.1 g frames within 0.14 m move it by at most 6e-4 * 0.14 / 0.54 = 1.6e-4 m.
  const double m1 = 0.35093, m2 = 0.19125;
  const double z = (m1 * 0.01855 + m2 * (-0.01532 + 0.11355)) / (m1 + m2);
  const double x = (m1 * 0.00198 + m2 * 0.01093) / (m1 + m2);
  EXPECT_NEAR(w.com_m[2], z, 1.6e-4);
  EXPECT_NEAR(w.com_m[0], x, 1.6e-4);
  // Tool = left_gripper origin: hand 0.11355 + endpoint 0.025 along the wrist's z.
  EXPECT_NEAR(chain.tool_offset_m[2], 0.11355 + 0.025, 1e-12);
  EXPECT_NEAR(chain.tool_offset_m[0], 0.0, 1e-12);
  // The elbow carries its 0.1 g visual link.
  EXPECT_NEAR(chain.joints[1].lumped.mass_kg, 3.22698 + 0.0001, 1e-12);
}

TEST(UrdfChain, PendulumPointMassHasNoCentralInertia) {
  const std::string path = write_urdf("pendulum_point.urdf", test::pendulum_urdf({}));
  const Chain chain = load_urdf_chain(path, "world", {"hinge"});
  EXPECT_DOUBLE_EQ(chain.joints[0].lumped.mass_kg, 1.0);
  EXPECT_DOUBLE_EQ(chain.joints[0].lumped.com_m[2], -0.5);
  for (double i : chain.joints[0].lumped.inertia_com_kgm2) EXPECT_NEAR(i, 0.0, 1e-15);
  EXPECT_DOUBLE_EQ(chain.tool_offset_m[2], -0.5);
}

// Expects load_urdf_chain to throw a UrdfError whose message names the file and `field`.
void expect_error(const std::string& path, const std::vector<std::string>& joints,
                  const std::string& field, const std::string& base = "world") {
  try {
    load_urdf_chain(path, base, joints);
    FAIL() << "no error for " << field;
  } catch (const UrdfError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path), std::string::npos) << what;
    EXPECT_NE(what.find(field), std::string::npos) << what;
  }
}

std::string replace(std::string s, const std::string& from, const std::string& to) {
  const auto at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return s.replace(at, from.size(), to);
}

TEST(UrdfChainErrors, MissingJointIsNamed) {
  const std::string path = write_urdf("e_missing.urdf", test::pendulum_urdf({}));
  expect_error(path, {"elbow"}, "joint 'elbow' not found");
}

TEST(UrdfChainErrors, ZeroMassNamesLinkAndField) {
  const std::string path =
      write_urdf("e_mass.urdf", replace(test::pendulum_urdf({}), "<mass value=\"1.000000\"/>", "<mass value=\"0\"/>"));
  expect_error(path, {"hinge"}, "link 'bob': <inertial><mass value> must be > 0");
}

TEST(UrdfChainErrors, MalformedXmlNamesTheFile) {
  const std::string path = write_urdf("e_xml.urdf", replace(test::pendulum_urdf({}), "</robot>", "</robt>"));
  expect_error(path, {"hinge"}, "not a valid URDF");
}

// TinyXML read past the text when it ended inside a multi-byte character (fuzz_urdf found it).
TEST(UrdfChainErrors, TextThatIsNotUtf8NamesTheByte) {
  const std::string urdf = test::pendulum_urdf({});
  const std::string cut = write_urdf("e_utf8_cut.urdf", urdf + "\xC7");  // a 2-byte lead, nothing after
  expect_error(cut, {"hinge"}, "not UTF-8 text: byte " + std::to_string(urdf.size()) + " starts no valid UTF-8");
  const std::string latin1 = write_urdf("e_utf8_latin1.urdf", replace(urdf, "</robot>", "<!-- M\xFCller --></robot>"));
  expect_error(latin1, {"hinge"}, "not UTF-8 text: byte " + std::to_string(urdf.find("</robot>") + 6));
  const std::string surrogate = write_urdf("e_utf8_surrogate.urdf", urdf + "\xED\xA0\x80");  // U+D800
  expect_error(surrogate, {"hinge"}, "not UTF-8 text: byte " + std::to_string(urdf.size()));
}

TEST(UrdfChain, Utf8OutsideAsciiIsRead) {
  const std::string path = write_urdf(
      "utf8.urdf", replace(test::pendulum_urdf({}), "</robot>", "<!-- M\xC3\xBCller, \xE2\x82\xAC, \xF0\x9F\xA4\x96 --></robot>"));
  EXPECT_EQ(load_urdf_chain(path, "world", {"hinge"}).joints.size(), 1u);
}

TEST(UrdfChainErrors, NonUnitAxis) {
  const std::string path =
      write_urdf("e_axis.urdf", replace(test::pendulum_urdf({}), "<axis xyz=\"0 1 0\"/>", "<axis xyz=\"0 2 0\"/>"));
  expect_error(path, {"hinge"}, "<axis xyz> must be a unit vector");
}

TEST(UrdfChainErrors, JointNotRevolute) {
  const std::string path = write_urdf("e_type.urdf", test::pendulum_urdf({}));
  expect_error(path, {"tip_fixed"}, "joint 'tip_fixed': type must be \"revolute\"");
}

TEST(UrdfChainErrors, BrokenChain) {
  // left_e0 does not hang from left_s0's child.
  expect_error(PURKINJE_BAXTER_URDF, {"left_s0", "left_e0"}, "joint 'left_e0': chain broken",
               "left_arm_mount");
}

TEST(UrdfChainErrors, NegativeMassNamesLinkAndValue) {
  const std::string path = write_urdf(
      "e_negative_mass.urdf", replace(test::pendulum_urdf({}), "<mass value=\"1.000000\"/>", "<mass value=\"-2\"/>"));
  expect_error(path, {"hinge"}, "link 'bob': <inertial><mass value> must be > 0 kg, got -2.000000");
}

TEST(UrdfChainErrors, MovingLinkWithoutInertialIsNamed) {
  std::string xml = test::pendulum_urdf({});
  const auto from = xml.find("<inertial>"), to = xml.find("</inertial>") + std::string("</inertial>").size();
  xml.erase(from, to - from);
  const std::string path = write_urdf("e_no_inertial.urdf", xml);
  expect_error(path, {"hinge"}, "link 'bob': no <inertial><mass>; a moving link needs mass > 0 kg");
}

TEST(UrdfChainErrors, ZeroAxisIsNotAUnitVector) {
  const std::string path =
      write_urdf("e_zero_axis.urdf", replace(test::pendulum_urdf({}), "<axis xyz=\"0 1 0\"/>", "<axis xyz=\"0 0 0\"/>"));
  expect_error(path, {"hinge"}, "joint 'hinge': <axis xyz> must be a unit vector, its norm is 0.000000");
}

TEST(UrdfChainErrors, ZeroEffortLimitIsNamed) {
  const std::string path = write_urdf("e_effort.urdf", test::pendulum_urdf({.effort_nm = 0.0}));
  expect_error(path, {"hinge"}, "joint 'hinge': <limit effort> must be > 0 N m");
}

TEST(UrdfChainErrors, EmptyLimitRangeIsNamed) {
  const std::string path = write_urdf(
      "e_range.urdf", replace(test::pendulum_urdf({}), "lower=\"-3.1\" upper=\"3.1\"", "lower=\"1\" upper=\"1\""));
  expect_error(path, {"hinge"}, "joint 'hinge': <limit lower> must be below upper");
}

TEST(UrdfChainErrors, NegativeVelocityLimitIsNamed) {
  const std::string path =
      write_urdf("e_velocity.urdf", replace(test::pendulum_urdf({}), "velocity=\"10\"", "velocity=\"-1\""));
  expect_error(path, {"hinge"}, "joint 'hinge': <limit velocity> must be >= 0 rad/s, got -1.000000");
}

// urdfdom refuses what its number reader cannot read (nan, inf, 1e999) before we see it:
// the error still names the file, and nothing is built from the number.
TEST(UrdfChainErrors, NonFiniteNumbersAreRefused) {
  const std::string base = test::pendulum_urdf({});
  const std::pair<std::string, std::string> cases[] = {
      {"<mass value=\"1.000000\"/>", "<mass value=\"nan\"/>"},
      {"<mass value=\"1.000000\"/>", "<mass value=\"1e999\"/>"},
      {"<axis xyz=\"0 1 0\"/>", "<axis xyz=\"0 inf 0\"/>"},
      {"velocity=\"10\"", "velocity=\"inf\""},
      {"<origin xyz=\"0 0 0\" rpy=\"0 0 0\"/>", "<origin xyz=\"0 0 nan\" rpy=\"0 0 0\"/>"},
  };
  int n = 0;
  for (const auto& [from, to] : cases) {
    const std::string path = write_urdf("e_nonfinite_" + std::to_string(n++) + ".urdf", replace(base, from, to));
    try {
      load_urdf_chain(path, "world", {"hinge"});
      ADD_FAILURE() << "no error for " << to;
    } catch (const UrdfError& e) {
      const std::string what = e.what();
      EXPECT_EQ(what.rfind(path + ": ", 0), 0u) << what;
      EXPECT_TRUE(what.find("not a valid URDF") != std::string::npos || what.find("finite") != std::string::npos)
          << what;
    }
  }
}

// Found by fuzz_urdf: a fixed joint that makes the pendulum's bob its own grandchild. urdfdom
// refuses the cycle (and leaks its graph: tests/fuzz/lsan.supp); the error names the file.
TEST(UrdfChainErrors, LinkWithTwoParentsIsRefused) {
  const std::string path = write_urdf(
      "e_cycle.urdf", replace(test::pendulum_urdf({}), "<child link=\"tip\"/>", "<child link=\"bob\"/>"));
#if defined(__SANITIZE_ADDRESS__)
  __lsan::ScopedDisabler urdfdom_leaks;  // urdfdom's leak, not ours
#endif
  expect_error(path, {"hinge"}, "not a valid URDF");
}

TEST(UrdfChainErrors, MissingFile) {
  expect_error("/nonexistent/arm.urdf", {"hinge"}, "cannot open");
}

// `arm init`'s walk: Baxter's left arm from its mount to the hand, or to the gripper welded
// below it, is the shipped arm file's seven joints; the right arm's hand is not below the left mount.
TEST(UrdfChain, TheJointsBetweenTwoLinksAreTheArmsChain) {
  EXPECT_EQ(chain_joints_between(PURKINJE_BAXTER_URDF, "left_arm_mount", "left_hand"), kLeftArm);
  EXPECT_EQ(chain_joints_between(PURKINJE_BAXTER_URDF, "left_arm_mount", "left_gripper"), kLeftArm);
  EXPECT_THROW(chain_joints_between(PURKINJE_BAXTER_URDF, "left_arm_mount", "right_hand"), UrdfError);
}

}  // namespace
}  // namespace purkinje::sim
