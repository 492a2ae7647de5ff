#include "arm_integrator.hpp"

namespace purkinje::sim::detail {

namespace {

// Simbody's own integrators, stepping to each boundary without interpolated states.
class SimbodyIntegrator final : public ArmIntegrator {
 public:
  SimbodyIntegrator(const SimTK::MultibodySystem& system, const ArmConfig& config) {
    if (config.integrator == "semi_explicit_euler2") {
      integrator_ = std::make_unique<SimTK::SemiExplicitEuler2Integrator>(system);
    } else {
      integrator_ = std::make_unique<SimTK::RungeKuttaMersonIntegrator>(system);
    }
    integrator_->setAccuracy(config.integrator_accuracy);
    integrator_->setMaximumStepSize(config.integrator_max_step_s);
    integrator_->setAllowInterpolation(false);
  }

  void initialize(const SimTK::State& s) override { integrator_->initialize(s); }

  void step_to(double boundary_s) override {
    SimTK::Integrator& integ = *integrator_;
    // Drop whatever was realized with the old inputs (after reset() the whole derivative)
    // and restart the method.
    integ.getState().invalidateAllCacheAtOrAbove(SimTK::Stage::Dynamics);
    integ.reinitialize(SimTK::Stage::Dynamics, false);
    // The first stepTo after a reinitialize may return without advancing.
    while (integ.getTime() < boundary_s) {
      if (integ.stepTo(boundary_s) == SimTK::Integrator::EndOfSimulation) break;
    }
  }

  const SimTK::State& state() const override { return integrator_->getState(); }
  std::uint64_t realizations() const override {
    return static_cast<std::uint64_t>(integrator_->getNumRealizations());
  }

 private:
  std::unique_ptr<SimTK::Integrator> integrator_;
};

}  // namespace

std::unique_ptr<ArmIntegrator> make_arm_integrator(const SimTK::MultibodySystem& system, const ArmConfig& config,
                                                   const StiffLayout& layout) {
  if (config.integrator == "ros2") return make_ros2_integrator(system, config, layout);
  return std::make_unique<SimbodyIntegrator>(system, config);
}

}  // namespace purkinje::sim::detail
