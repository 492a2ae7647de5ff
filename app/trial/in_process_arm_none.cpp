#include "trial/forward_kinematics.hpp"
#include "trial/in_process_arm.hpp"

namespace purkinje::app {

bool have_simulator() noexcept { return false; }

std::unique_ptr<InProcessArm> make_in_process_arm(const sim::ArmConfig&) { 
  throw NoSimulatorError("this build has no simulator (built with PURKINJE_BUILD_SIM=OFF); use --hal dds");
}

ForwardKinematics make_forward_kinematics(const sim::ArmConfig&) { return {}; }
JointDynamics make_joint_dynamics(const sim::ArmConfig&) { return {}; }
std::unique_ptr<TorqueHold> make_gravity_hold(const sim::ArmConfig&, bool) { return nullptr; }

}  // namespace purkinje::app
