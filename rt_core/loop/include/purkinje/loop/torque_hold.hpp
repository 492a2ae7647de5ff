// How the loop holds an arm that offers only torque: the torque that keeps it at a pose against
// gravity. The loop knows no arm model, so the app (which does) installs one; without it a
// torque-only arm is held with zero torque and gravity acts.
#pragma once

#include "purkinje/types/joint_types.hpp"

namespace purkinje {

class TorqueHold {
 public:
  virtual ~TorqueHold() = default;
  // RT: never allocates, locks, logs, throws or makes a system call. The torque (N m) per joint
  // that holds the arm at `hold_rad`; `state` is this tick's measurement, or null while the
  // state is stale (then the hold is open loop, against gravity at `hold_rad`).
  virtual void hold_torque_nm(const JointVector& hold_rad, const JointState* state,
                              JointVector& torque_nm) noexcept = 0;
};

}  // namespace purkinje
