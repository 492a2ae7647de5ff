// examples/pendulum_hal, built out of tree against the installed SDK (purkinje::hal_api alone)
// and installed, is found there, loads, and carries the loop: the installed hold plugin holds
// the pendulum where the hold's spring balances gravity, kp (q0 - q) = m g l sin(q).
#include <dlfcn.h>

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>

#include "pendulum_hardware.hpp"
#include "purkinje/loop/control_loop.hpp"
#include "purkinje/services/plugin_loader.hpp"

namespace purkinje {
namespace {

const std::string kModule = PURKINJE_SDK_HAL_MODULE;
const std::string kPluginDir = PURKINJE_SDK_PLUGIN_DIR;
constexpr double kRateHz = 500.0;
constexpr double kHoldKpNmPerRad = 30.0;  // hold's default stiffness (plugins/hold)
constexpr double kStartRad = 0.3;

struct Still final : ReferenceSource {
  void sample(std::uint64_t, JointReference& out) noexcept override {
    out = JointReference{};
    out.dof = 1;
    out.position_rad[0] = kStartRad;
  }
};

// The angle where kp (q0 - q) = m g l sin(q), by Newton's method from q0.
double hold_equilibrium_rad(const pendulum_hal::PendulumParams& p) {
  const double mgl = p.mass_kg * p.gravity_m_s2 * p.length_m;
  double q = kStartRad;
  for (int i = 0; i < 50; ++i) q -= (kHoldKpNmPerRad * (kStartRad - q) - mgl * std::sin(q)) / (-kHoldKpNmPerRad - mgl * std::cos(q));
  return q;
}

class InstalledHal : public ::testing::Test {
 protected:
  void SetUp() override {
    handle_ = dlopen(kModule.c_str(), RTLD_NOW | RTLD_LOCAL);
    ASSERT_NE(handle_, nullptr) << dlerror();
    create_ = reinterpret_cast<Create>(dlsym(handle_, "pendulum_hal_create"));
    destroy_ = reinterpret_cast<Destroy>(dlsym(handle_, "pendulum_hal_destroy"));
    ASSERT_NE(create_, nullptr);
    ASSERT_NE(destroy_, nullptr);
  }
  void TearDown() override {
    if (handle_ != nullptr) dlclose(handle_);
  }
  using Create = HardwareInterface* (*)(const pendulum_hal::PendulumParams*);
  using Destroy = void (*)(HardwareInterface*);
  void* handle_ = nullptr;
  Create create_ = nullptr;
  Destroy destroy_ = nullptr;
};

TEST_F(InstalledHal, TheBackendCarriesTheLoopAndHoldSettlesWhereItsSpringBalancesGravity) {
  pendulum_hal::PendulumParams params;
  params.period_s = 1.0 / kRateHz;
  params.start_rad = kStartRad;
  const std::unique_ptr<HardwareInterface, Destroy> pendulum(create_(&params), destroy_);
  ASSERT_NE(pendulum, nullptr);
  EXPECT_STREQ(pendulum->name(), "pendulum");
  ASSERT_EQ(pendulum->dof(), 1u);
  EXPECT_TRUE(pendulum->steps_time());

  LoadedController hold = LoadedController::load("hold", {kPluginDir});
  ControllerConfig config;
  config.dof = pendulum->dof();
  config.period_s = params.period_s;
  config.joint_names = pendulum->joint_names();
  config.effort_limit_nm = pendulum->effort_limit_nm();
  hold.configure(config);

  Still reference;
  ControlLoop loop(*pendulum, {kRateHz, ClockMode::kLockstep, 0});
  loop.set_reference(&reference);
  ASSERT_TRUE(loop.set_controller(&hold.controller()));
  // Damping (b + kd) / (2 sqrt((kp + m g l) I)) = 0.34: the error decays by e every 0.25 s,
  // so after 10 s it is e^-40 of the 0.06 rad sag, far below the tolerance.
  const Status ran = loop.run_ticks(static_cast<std::uint64_t>(10.0 * kRateHz));
  ASSERT_TRUE(ran) << ran.message;
  JointState state;
  ASSERT_TRUE(pendulum->read(state));
  EXPECT_NEAR(state.position_rad[0], hold_equilibrium_rad(params), 1e-9);
  EXPECT_NEAR(state.velocity_rad_s[0], 0.0, 1e-9);
  EXPECT_NEAR(state.stamp_s, 10.0, 1e-9);  // lockstep: the backend's time is the loop's ticks
}

TEST_F(InstalledHal, ABadParameterIsRefusedAtTheEntryPoint) {
  pendulum_hal::PendulumParams params;
  params.length_m = 0.0;
  EXPECT_EQ(create_(&params), nullptr);  // ConfigError inside, no exception across the C boundary
}

}  // namespace
}  // namespace purkinje
