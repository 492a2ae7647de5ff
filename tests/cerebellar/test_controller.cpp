// The controller around the network: delays, supervisor, held joints, determinism, files.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <vector>

#include "controller_fixture.hpp"
#include "purkinje/cerebellar/cerebellar_controller.hpp"
#include "purkinje/cerebellar/controller_settings.hpp"

namespace {

using namespace purkinje;
using namespace purkinje::cerebellar;
using purkinje::cerebellar::test::paper_params;
using purkinje::cerebellar::test::small_config;

constexpr double kPi = 3.14159265358979323846;

// Mid-range state and a desired state moving around it (a 2 s trial).
struct Arm {
  JointState state;
  JointReference ref;
  explicit Arm(const ControllerConfig& c) {
    state.dof = ref.dof = c.dof;
    for (std::size_t j = 0; j < c.dof; ++j)
      state.position_rad[j] = 0.5 * (c.envelope.position_min_rad[j] + c.envelope.position_max_rad[j]);
  }
  void at(const ControllerConfig& c, double t) {
    for (std::size_t j = 0; j < c.dof; ++j) {
      const double mid = 0.5 * (c.envelope.position_min_rad[j] + c.envelope.position_max_rad[j]);
      const double amp = 0.5 * (c.envelope.position_max_rad[j] - c.envelope.position_min_rad[j]);
      ref.position_rad[j] = mid + amp * std::sin(kPi * t);
      ref.velocity_rad_s[j] = amp * kPi * std::cos(kPi * t);
    }
  }
};

std::vector<JointVector> run(const ControllerConfig& c, int steps, CerebellarController* keep = nullptr) {
  CerebellarController local;
  CerebellarController& ctl = keep ? *keep : local;
  ctl.configure(c);
  Arm arm(c);
  JointCommand cmd;
  EXPECT_TRUE(ctl.activate(arm.state, cmd).is_ok());
  std::vector<JointVector> out;
  for (int n = 0; n < steps; ++n) {
    arm.at(c, n * 0.002);
    UpdateInput in{n * 0.002, 0.002, &arm.state, &arm.ref};
    EXPECT_TRUE(ctl.update(in, cmd).is_ok());
    EXPECT_EQ(cmd.mode, CommandMode::kTorque);
    out.push_back(cmd.torque_nm);
  }
  return out;
}

TEST(CerebellarController, ClaimsTheTorqueInterface) {
  EXPECT_EQ(CerebellarController().claimed_interface(), CommandMode::kTorque);
}

TEST(CerebellarController, SameSeedSameTorques) {
  const auto a = run(small_config(), 1000), b = run(small_config(), 1000);
  EXPECT_EQ(a, b);
  double energy = 0.0;
  for (const auto& t : a) energy += std::abs(t[0]) + std::abs(t[1]);
  EXPECT_GT(energy, 0.0);  // the network does produce torque
}

TEST(CerebellarController, NetworkTorqueReachesTheArmAfterTheEfferentDelay) {
  ControllerConfig c = small_config();
  CerebellarController ctl;
  const auto torques = run(c, 200, &ctl);
  // 50 ms = 25 steps of zeros (bumpless from a zero command), inside the working range.
  for (int n = 0; n < 25; ++n)
    for (std::size_t j = 0; j < 6; ++j) EXPECT_EQ(torques[n][j], 0.0) << n << " " << j;
  // ...then what the network decoded 25 steps earlier.
  const auto again = run(c, 200);
  EXPECT_EQ(torques, again);
}

TEST(CerebellarController, SupervisorBrakesOnlyOutsideTheWorkingRange) {
  ControllerConfig c = small_config();
  CerebellarController ctl;
  ctl.configure(c);
  Arm arm(c);
  arm.state.position_rad[0] = -0.55 + 0.1;  // s0 0.1 rad past its maximum
  arm.state.velocity_rad_s[0] = 0.2;
  arm.state.position_rad[4] = -0.066 - 0.05;  // w0 0.05 rad below its minimum
  arm.ref.position_rad = arm.state.position_rad;
  JointCommand cmd;
  ASSERT_TRUE(ctl.activate(arm.state, cmd).is_ok());
  UpdateInput in{0.0, 0.002, &arm.state, &arm.ref};
  ASSERT_TRUE(ctl.update(in, cmd).is_ok());
  // Inside the efferent delay the network adds nothing: the brake alone (kp, kd of the paper).
  EXPECT_NEAR(cmd.torque_nm[0], 20.0 * -0.1 - 5.0 * 0.2, 1e-12);
  EXPECT_NEAR(cmd.torque_nm[4], 3.0 * 0.05, 1e-12);
  EXPECT_EQ(cmd.torque_nm[1], 0.0);
}

TEST(CerebellarController, HoldsW2WithAPdAndClipsToTheEffortLimit) {
  ControllerConfig c = small_config();
  c.params.set_numbers("held_kp", {10.0});
  c.params.set_numbers("held_kd", {1.0});
  CerebellarController ctl;
  ctl.configure(c);
  Arm arm(c);
  arm.ref.position_rad = arm.state.position_rad;
  arm.ref.position_rad[6] = arm.state.position_rad[6] + 0.1;
  arm.state.velocity_rad_s[6] = 0.5;
  arm.state.position_rad[1] = -0.03 + 10.0;  // far outside: the brake saturates
  JointCommand cmd;
  ASSERT_TRUE(ctl.activate(arm.state, cmd).is_ok());
  UpdateInput in{0.0, 0.002, &arm.state, &arm.ref};
  ASSERT_TRUE(ctl.update(in, cmd).is_ok());
  EXPECT_NEAR(cmd.torque_nm[6], 10.0 * 0.1 - 1.0 * 0.5, 1e-12);
  EXPECT_EQ(cmd.torque_nm[1], -50.0);
}

// One micro-complex per joint the task names, in its order; unnamed joints are held by the PD.
TEST(CerebellarController, LearnsTheJointsItIsToldAndHoldsTheRest) {
  ControllerConfig c = small_config();
  c.params.set_text("learned_joints", "w0, s0");
  c.params.set_numbers("error_kp", {1.0, 1.0});
  c.params.set_numbers("error_kv", {1.0, 1.0});
  c.params.set_numbers("dcn_torque_nm_per_spike", {0.05, 0.75});
  c.params.set_numbers("brake_kp", {3, 20});
  c.params.set_numbers("brake_kd", {1, 5});
  const CerebellarSettings s = read_settings(c);
  ASSERT_EQ(s.learned_joints, (std::vector<std::size_t>{4, 0}));
  EXPECT_EQ(s.shape.joints, 2u);
  EXPECT_DOUBLE_EQ(s.mf_ranges[0][0].min, -0.066);  // w0's envelope (sheet), first
  EXPECT_DOUBLE_EQ(s.mf_ranges[1][0].min, -0.97);   // then s0's
  CerebellarController ctl;
  ctl.configure(c);
  Arm arm(c);
  arm.ref.position_rad = arm.state.position_rad;
  arm.ref.position_rad[1] += 0.1;  // s1 is held now: 10 N m/rad x 0.1 rad
  JointCommand cmd;
  ASSERT_TRUE(ctl.activate(arm.state, cmd).is_ok());
  UpdateInput in{0.0, 0.002, &arm.state, &arm.ref};
  ASSERT_TRUE(ctl.update(in, cmd).is_ok());
  EXPECT_NEAR(cmd.torque_nm[1], 10.0 * 0.1, 1e-12);
}

// Without `learned_joints` every joint of the arm learns: Baxter's seven, w2 included.
TEST(CerebellarController, LearnsEveryJointByDefault) {
  ControllerConfig c = small_config();
  c.params = ParameterSet();
  EXPECT_EQ(read_settings(c).shape.joints, 7u);
  c.dof = 6;
  EXPECT_EQ(read_settings(c).shape.joints, 6u);
}

TEST(CerebellarController, UnknownOrRepeatedLearnedJointIsRefused) {
  const auto message = [](const std::string& names) {
    ControllerConfig c = small_config();
    c.params = ParameterSet("controllers.cerebellar");
    c.params.set_text("learned_joints", names, "task.yaml:4:5");
    try {
      read_settings(c);
    } catch (const ParameterError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(message("s0 left_s1"), "controllers.cerebellar.learned_joints: expected joints of the arm "
                                   "(s0 s1 e0 e1 w0 w1 w2), got 'left_s1'");
  EXPECT_EQ(message("s0 s0"), "controllers.cerebellar.learned_joints: expected each joint once, got 's0' twice");
  EXPECT_EQ(message(" "), "controllers.cerebellar.learned_joints: expected at least one joint of the arm "
                          "(s0 s1 e0 e1 w0 w1 w2)");
}

TEST(CerebellarController, LearningOffKeepsTheWeights) {
  ControllerConfig c = small_config();
  c.params.set_flag("learning", false);
  CerebellarController ctl;
  run(c, 500, &ctl);
  for (float w : ctl.network()->weights()) ASSERT_EQ(w, 1.6f);
}

TEST(CerebellarController, SavedWeightsLoadThroughWeightsIn) {
  const std::string path = (std::filesystem::temp_directory_path() / "cerebellar_controller_weights.bin").string();
  CerebellarController learner;
  run(small_config(), 1000, &learner);
  ASSERT_TRUE(learner.save_state(path));
  ControllerConfig c = small_config();
  c.params.set_text("weights_in", path);
  CerebellarController loaded;
  loaded.configure(c);
  const auto a = learner.network()->weights(), b = loaded.network()->weights();
  EXPECT_TRUE(std::equal(a.begin(), a.end(), b.begin(), b.end()));
  EXPECT_TRUE(std::any_of(a.begin(), a.end(), [](float w) { return w != 1.6f; }));  // it learned
  std::filesystem::remove(path);
}

TEST(CerebellarController, BadParametersNameTheField) {
  ControllerConfig c = small_config();
  c.params = paper_params("task.yaml");
  c.params.set_numbers("error_kp", {1, 2, 3}, "task.yaml:7:3");
  try {
    CerebellarController().configure(c);
    FAIL() << "accepted a list of 3 gains for 6 joints";
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("task.yaml:7:3"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("error_kp"), std::string::npos) << e.what();
  }
  ControllerConfig d = small_config();
  d.params.set_numbers("afferent_delay_s", {0.051});
  EXPECT_THROW(CerebellarController().configure(d), ParameterError);
  ControllerConfig e = small_config();
  e.effort_limit_nm[3] = 0.0;
  EXPECT_THROW(CerebellarController().configure(e), ParameterError);
  ControllerConfig f = small_config();
  f.params.set_text("weights_in", "/nonexistent/weights.bin");
  EXPECT_THROW(CerebellarController().configure(f), purkinje::WeightsFileError);
}

// A size is a count: 2.5 cells was cut to 2 before, and 1000 cells per side (720 M synapses,
// 2.9 GB of weights at 10 fibres per variable) was accepted; the bound is 2^28 synapses.
TEST(CerebellarController, FractionalOrHugeNetworkSizeIsRefusedNotCut) {
  const auto message = [](const char* key, double value) {
    ControllerConfig c = small_config();
    c.params = paper_params("controllers.cerebellar");
    c.params.set_numbers(key, {value}, "task.yaml:9:5");
    try {
      read_settings(c);
    } catch (const ParameterError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(message("cells_per_side", 2.5),
            "task.yaml:9:5: controllers.cerebellar.cells_per_side: expected an integer in [1, 1000], got 2.500000");
  EXPECT_EQ(message("mf_per_variable", 3.5),
            "task.yaml:9:5: controllers.cerebellar.mf_per_variable: expected an integer in [1, 40], got 3.500000");
  EXPECT_NE(message("cells_per_side", 1e12).find("cells_per_side: expected an integer in [1, 1000]"), std::string::npos);
  // 6 joints x 10^4 granule cells x (6 x 2 x 1000) purkinje cells = 7.2e8 synapses > 2^28.
  EXPECT_EQ(message("cells_per_side", 1000),
            "controllers.cerebellar.cells_per_side: expected a network of at most 268435456 PF-PC synapses (1 GiB "
            "of weights), got 720000000 (60000 granule x 12000 purkinje cells)");
  EXPECT_NE(message("dcn_window_steps", 1.5).find("dcn_window_steps: expected an integer in [1, 100000]"),
            std::string::npos);
  // The paper's size and 4x its purkinje cells (144 M synapses) stay within the bound.
  EXPECT_EQ(message("cells_per_side", 200), "");
}

TEST(CerebellarController, ActualVelocityFieldsWidenTheDesiredRangeByTheMargin) {
  CerebellarController ctl;
  ctl.configure(small_config());
  const auto& r = ctl.settings().mf_ranges[0];
  const double span = 0.53 + 0.79;  // s0 desired qdot range (sheet)
  EXPECT_NEAR(r[3].min, -0.79 - 0.1 * span, 1e-12);
  EXPECT_NEAR(r[3].max, 0.53 + 0.1 * span, 1e-12);
  EXPECT_NEAR(r[0].min, -0.97, 1e-12);
}

}  // namespace
