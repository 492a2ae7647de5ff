// Recordings made by our own simulation of an arm whose dynamics we chose: the arm, on rigid
// joints so the commanded torque is the joint torque, tracks a multi-sine with the model's
// inverse dynamics plus a little PD, and each control period is written in the dataset's
// layout (ang_<joint>, vel_<joint>, torq_<joint>) at 500 Hz.
#pragma once

#include <cmath>
#include <fstream>
#include <functional>
#include <numbers>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "purkinje/sim/simbody_arm.hpp"

namespace purkinje::sim::test {

struct MultiSine {
  std::vector<double> centre_rad, amplitude_rad;  // per joint
  std::vector<double> frequencies_hz;             // shared; each joint its own phases
  double phase_seed = 0.0;
  double ramp_s = 1.0;  // the swing fades in as sin^2 from rest

  struct Motion {
    JointVector q{}, qdot{}, qddot{};
  };

  Motion at(double t) const {
    constexpr double kPi = std::numbers::pi;
    // w(t) = sin^2(pi t / 2 T) up to T, then 1, and its first two derivatives.
    double w = 1.0, dw = 0.0, ddw = 0.0;
    if (t < ramp_s) {
      const double a = kPi / (2.0 * ramp_s);
      w = std::sin(a * t) * std::sin(a * t);
      dw = a * std::sin(2.0 * a * t);
      ddw = 2.0 * a * a * std::cos(2.0 * a * t);
    }
    Motion m;
    for (std::size_t j = 0; j < centre_rad.size(); ++j) {
      double s = 0.0, ds = 0.0, dds = 0.0;
      for (std::size_t i = 0; i < frequencies_hz.size(); ++i) {
        const double omega = 2.0 * kPi * frequencies_hz[i];
        const double a = amplitude_rad[j] / static_cast<double>(frequencies_hz.size());
        const double phase = phase_seed + 0.9 * static_cast<double>(j) + 2.1 * static_cast<double>(i * (j + 1));
        s += a * std::sin(omega * t + phase);
        ds += a * omega * std::cos(omega * t + phase);
        dds -= a * omega * omega * std::sin(omega * t + phase);
      }
      m.q[j] = centre_rad[j] + w * s;
      m.qdot[j] = dw * s + w * ds;
      m.qddot[j] = ddw * s + 2.0 * dw * ds + w * dds;
    }
    return m;
  }
};

// The sample k torque is the mean of the commands held over the periods before and after
// it: the central difference the acceleration estimate takes spans both, so this is the
// torque its acceleration belongs to (to second order in the period).
// `sensor_error(j, qdot)` is added to joint j's logged torque (a flawed torque sensor).
inline void log_simulated_recording(const ArmConfig& truth, const MultiSine& motion, double duration_s,
                                    const std::string& path,
                                    const std::function<double(std::size_t, double)>& sensor_error = nullptr) {
  SimbodyArm arm(truth);
  const std::size_t dof = arm.dof();
  arm.reset(motion.at(0.0).q);
  // A PD only mops up integration error (the feedforward is the arm's exact model): per joint
  // a critically damped 5 Hz loop on the joint's own inertia, M_jj at the start, far below
  // the 500 Hz loop's limit.
  const JointVector q0 = motion.at(0.0).q;
  const JointVector still = arm.model().inverse_dynamics_nm(q0, JointVector{}, JointVector{});
  JointVector kP{}, kD{};
  for (std::size_t j = 0; j < dof; ++j) {
    JointVector unit{};
    unit[j] = 1.0;
    const double inertia = arm.model().inverse_dynamics_nm(q0, JointVector{}, unit)[j] - still[j];
    const double omega = 2.0 * std::numbers::pi * 5.0;
    kP[j] = omega * omega * inertia;
    kD[j] = 2.0 * omega * inertia;
  }
  std::ofstream out(path);
  const char* kinds[] = {"ang_", "vel_", "torq_"};
  for (std::size_t c = 0; c < 3; ++c)
    for (std::size_t j = 0; j < dof; ++j) out << (c + j > 0 ? " " : "") << kinds[c] << truth.joints[j];
  out << "\n";
  out.precision(17);
  JointCommand command;
  command.mode = CommandMode::kTorque;
  command.dof = dof;
  JointVector previous{};
  const auto periods = static_cast<std::size_t>(duration_s / truth.control_period_s);
  for (std::size_t k = 0; k < periods; ++k) {
    JointState s;
    arm.read(s);
    const MultiSine::Motion m = motion.at(s.stamp_s);
    const JointVector feedforward = arm.model().inverse_dynamics_nm(m.q, m.qdot, m.qddot);
    for (std::size_t j = 0; j < dof; ++j)
      command.torque_nm[j] =
          feedforward[j] + kP[j] * (m.q[j] - s.position_rad[j]) + kD[j] * (m.qdot[j] - s.velocity_rad_s[j]);
    if (k > 0) {
      for (std::size_t j = 0; j < dof; ++j) out << (j > 0 ? " " : "") << s.position_rad[j];
      for (std::size_t j = 0; j < dof; ++j) out << " " << s.velocity_rad_s[j];
      for (std::size_t j = 0; j < dof; ++j)
        out << " " << 0.5 * (previous[j] + command.torque_nm[j]) + (sensor_error ? sensor_error(j, s.velocity_rad_s[j]) : 0.0);
      out << "\n";
    }
    previous = command.torque_nm;
    ASSERT_TRUE(arm.write(command));
  }
}

}  // namespace purkinje::sim::test
