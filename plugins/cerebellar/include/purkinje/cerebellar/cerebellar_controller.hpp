// The cerebellar torque controller (the paper's closed loop): MF and CF encoding of the
// afferent-delayed state, the spiking network, DCN decoding, the efferent delay, the
// supervisor brake, and a PD holding the joints the paper does not learn (w2 on).
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "purkinje/cerebellar/cerebellum_engine.hpp"
#include "purkinje/cerebellar/climbing_fibre_encoder.hpp"
#include "purkinje/cerebellar/controller_settings.hpp"
#include "purkinje/cerebellar/dcn_decoder.hpp"
#include "purkinje/cerebellar/joint_delay_line.hpp"
#include "purkinje/cerebellar/mossy_fibre_encoder.hpp"
#include "purkinje/cerebellar/step_worker.hpp"
#include "purkinje/plugin_api/controller_interface.hpp"

namespace purkinje::cerebellar {

class DcnRaster;  // src/dcn_raster.hpp

class CerebellarController final : public Controller {
 public:
  ~CerebellarController() override;
  const char* name() const noexcept override { return "cerebellar"; }
  CommandMode claimed_interface() const noexcept override { return CommandMode::kTorque; }

  void configure(const ControllerConfig& config) override;
  Status activate(const JointState& state, const JointCommand& last_command) noexcept override;
  Status update(const UpdateInput& input, JointCommand& command) noexcept override;
  void deactivate() noexcept override { settle(); }
  void cleanup() override;
  // Writes the learned PF-PC weights (weights_file.hpp); throws WeightsFileError on I/O errors.
  bool save_state(const std::string& path) const override;
  // Reads the weights and the climbing fibres' random state saved by save_state (so a resumed run
  // continues the same stream) into the configured network; throws WeightsFileError
  // (and keeps the present weights) when the file is truncated, corrupt or of another size.
  bool load_state(const std::string& path) override;

  // Null before configure. The engine of the `engine` parameter; the typed views are null
  // for the other engine. Each view first lets a step running on the second core finish.
  const CerebellumEngine* network() const noexcept { return settle(), network_.get(); }
  CerebellumEngine* network() noexcept { return settle(), network_.get(); }
  const FastCerebellarNetwork* fast_network() const noexcept;
  const CerebellarNetwork* reference_network() const noexcept;
  const CerebellarSettings& settings() const noexcept { return settings_; }
  // Whether the network steps on a second core (the `pipeline` parameter, resolved at configure).
  bool pipelined() const noexcept { return worker_ != nullptr; }
  // Last step's instructive signal and network torque (before the efferent delay), per micro-complex.
  const JointVector& error() const noexcept { return error_; }
  const JointVector& network_torque_nm() const noexcept { return settle(), network_torque_nm_; }

 private:
  // RT: encodes the step's input, steps the network and decodes the DCN into network_torque_nm_.
  void step_network() noexcept;
  // RT: waits for the step running on the second core, if any.
  void settle() const noexcept {
    if (worker_) worker_->wait();
  }

  CerebellarSettings settings_;
  std::size_t dof_ = 0;
  // Each arm joint's micro-complex (its index in settings_.learned_joints), kHeld for a held joint.
  static constexpr std::size_t kHeld = kMaxJoints;
  std::array<std::size_t, kMaxJoints> micro_complex_{};
  JointVector effort_limit_nm_{};
  std::uint64_t seed_ = 0;
  std::unique_ptr<CerebellumEngine> network_;
  MossyFibreEncoder mossy_;
  ClimbingFibreEncoder climbing_;
  DcnDecoder decoder_;
  JointDelayLine afferent_q_, afferent_qdot_;     // what the network senses
  JointDelayLine cause_q_, cause_qdot_;           // the desired state that caused it
  JointDelayLine efferent_;                       // torque on its way to the arm (one step
                                                  // shorter when pipelined: the step adds one)
  std::vector<std::uint32_t> mf_spikes_, cf_spikes_;
  std::vector<double> decoded_nm_;
  JointVector error_{};
  JointVector network_torque_nm_{};
  std::shared_ptr<DcnRaster> dcn_raster_;  // shared_ptr: its type is complete only in the .cpp
  // The step's input, copied so the caller's may change while the step runs.
  JointVector step_q_des_{}, step_qdot_des_{}, step_q_sensed_{}, step_qdot_sensed_{};
  // Last: destroyed first, so its thread stops before what the step touches goes.
  std::unique_ptr<StepWorker> worker_;
};

}  // namespace purkinje::cerebellar
