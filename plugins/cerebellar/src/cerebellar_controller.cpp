#include "purkinje/cerebellar/cerebellar_controller.hpp"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <stdexcept>

#include <filesystem>

#include "dcn_raster.hpp"
#include "purkinje/cerebellar/memory_need.hpp"
#include "purkinje/cerebellar/weights_file.hpp"
#include "purkinje/types/error.hpp"

namespace purkinje::cerebellar {

namespace {

// Off-RT, before the network allocates: say what it needs and refuse a machine with less.
void check_machine_memory(const CerebellarSettings& s) {
  const MemoryNeed need = network_memory_need(s.shape, s.network.plasticity.ltd_history_capacity);
  std::fprintf(stderr, "cerebellar: %zu granule x %zu Purkinje cells (%.1f M PF-PC synapses) need about %.0f MB\n",
               s.shape.gc_count(), s.shape.pc_count(), static_cast<double>(s.shape.gc_count() * s.shape.pc_count()) / 1e6,
               static_cast<double>(need.total_bytes) / (1024.0 * 1024.0));
  std::stringstream meminfo;
  meminfo << std::ifstream("/proc/meminfo").rdbuf();
  check_memory(need, mem_available_bytes(meminfo.str()));
}

}  // namespace

CerebellarController::~CerebellarController() = default;

void CerebellarController::configure(const ControllerConfig& config) {
  worker_.reset();  // configured again: the old step's thread stops before anything it touches changes
  settings_ = read_settings(config);
  const CerebellarSettings& s = settings_;
  // Before the network is built: a refusal costs nothing.
  const unsigned cpus = usable_cpus();
  if (s.pipeline == PipelineMode::kAlways && cpus < 2)
    throw ParameterError("cerebellar: pipeline: always needs 2 CPUs, and this process may use " +
                             std::to_string(cpus) + " (its affinity mask); use pipeline: auto or never");
  dof_ = config.dof;
  micro_complex_.fill(kHeld);
  for (std::size_t k = 0; k < s.learned_joints.size(); ++k) micro_complex_[s.learned_joints[k]] = k;
  effort_limit_nm_ = config.effort_limit_nm;
  seed_ = config.seed;
  check_machine_memory(s);
  network_ = make_engine(s.engine, s.shape, s.network);
  if (!s.weights_in.empty()) load_weights(s.weights_in, s.shape, network_->weights());
  mossy_ = MossyFibreEncoder(s.shape, s.mf_ranges);
  climbing_ = ClimbingFibreEncoder(s.shape, s.climbing, config.period_s, seed_);
  decoder_ = DcnDecoder(s.shape, s.dcn_nm_per_spike, s.dcn_window_steps);
  afferent_q_ = JointDelayLine(s.afferent_delay_steps);
  afferent_qdot_ = JointDelayLine(s.afferent_delay_steps);
  cause_q_ = JointDelayLine(s.afferent_delay_steps + s.efferent_delay_steps);
  cause_qdot_ = JointDelayLine(s.afferent_delay_steps + s.efferent_delay_steps);
  mf_spikes_.assign(s.shape.joints * NetworkShape::kVariables, 0);
  cf_spikes_.assign(s.shape.pc_count(), 0);
  decoded_nm_.assign(s.shape.joints, 0.0);
  dcn_raster_ = std::make_shared<DcnRaster>(config.params, s.shape.pc_count());

  const bool pipelined = s.pipeline == PipelineMode::kAlways ||
                         (s.pipeline == PipelineMode::kAuto && cpus >= 2 && s.efferent_delay_steps >= 1);
  // Pipelined, a step's torque is read one tick after it was computed: that tick is part of the delay.
  efferent_ = JointDelayLine(pipelined ? s.efferent_delay_steps - 1 : s.efferent_delay_steps);
  if (pipelined) worker_ = std::make_unique<StepWorker>([this] { step_network(); });
}

Status CerebellarController::activate(const JointState& state, const JointCommand& last_command) noexcept {
  if (!network_) return Status::error("cerebellar: activate before configure");
  if (state.dof != dof_) return Status::error("cerebellar: state dof differs from the configured dof");
  settle();
  // As if the arm had rested here with its desired state equal to its state: no error yet.
  const JointVector zero{};
  afferent_q_.fill(state.position_rad);
  afferent_qdot_.fill(state.velocity_rad_s);
  cause_q_.fill(state.position_rad);
  cause_qdot_.fill(zero);
  // Bumpless: the torques already on their way are the last command's; after a position-mode
  // controller, the torque the springs carry now (what that controller's motors were applying).
  const JointVector& in_flight_nm = last_command.mode == CommandMode::kTorque ? last_command.torque_nm : state.effort_nm;
  efferent_.fill(in_flight_nm);
  // Pipelined, the first update pushes this before any step has run: the same torque again.
  if (worker_) network_torque_nm_ = in_flight_nm;
  network_->reset_activity();
  decoder_.reset();
  return Status::ok();
}

Status CerebellarController::update(const UpdateInput& input, JointCommand& command) noexcept {
  if (!network_) return Status::error("cerebellar: update before configure");
  if (input.state == nullptr || input.reference == nullptr) return Status::error("cerebellar: no state or reference");
  if (input.state->dof != dof_) return Status::error("cerebellar: state dof differs from the configured dof");
  const JointState& state = *input.state;
  const JointReference& ref = *input.reference;
  const CerebellarSettings& s = settings_;
  const std::size_t n = s.shape.joints;
  settle();  // the previous step's torque is in network_torque_nm_, and error_ is free

  const JointVector& q_sensed = afferent_q_.push(state.position_rad);
  const JointVector& qdot_sensed = afferent_qdot_.push(state.velocity_rad_s);
  const JointVector& q_cause = cause_q_.push(ref.position_rad);
  const JointVector& qdot_cause = cause_qdot_.push(ref.velocity_rad_s);
  // The network's inputs, one per micro-complex: the learned joints' states.
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t j = s.learned_joints[k];
    error_[k] = s.error_kp[k] * (q_cause[j] - q_sensed[j]) + s.error_kv[k] * (qdot_cause[j] - qdot_sensed[j]);
    step_q_des_[k] = ref.position_rad[j];
    step_qdot_des_[k] = ref.velocity_rad_s[j];
    step_q_sensed_[k] = q_sensed[j];
    step_qdot_sensed_[k] = qdot_sensed[j];
  }
  // Pipelined: this tick's step runs beside the arm's, and the torque arriving now is the
  // previous step's, through a line one step shorter: the same torque as stepping here.
  if (!worker_) step_network();
  const JointVector& arriving = efferent_.push(network_torque_nm_);
  if (worker_) worker_->post();

  command.mode = CommandMode::kTorque;
  command.dof = dof_;
  for (std::size_t j = 0; j < dof_; ++j) {
    const double q = state.position_rad[j], qdot = state.velocity_rad_s[j];
    double tau = 0.0;
    if (const std::size_t k = micro_complex_[j]; k < n) {
      tau = arriving[k];
      // Supervisor: a brake acting only outside the working range.
      if (q < s.working_min_rad[k]) tau += s.brake_kp[k] * (s.working_min_rad[k] - q) - s.brake_kd[k] * qdot;
      if (q > s.working_max_rad[k]) tau += s.brake_kp[k] * (s.working_max_rad[k] - q) - s.brake_kd[k] * qdot;
    } else {
      tau = s.held_kp * (ref.position_rad[j] - q) + s.held_kd * (ref.velocity_rad_s[j] - qdot);
    }
    command.torque_nm[j] = std::clamp(tau, -effort_limit_nm_[j], effort_limit_nm_[j]);
  }
  return Status::ok();
}

void CerebellarController::step_network() noexcept {
  mossy_.encode(step_q_des_, step_q_sensed_, step_qdot_des_, step_qdot_sensed_, mf_spikes_);
  const std::size_t n_cf = climbing_.encode({error_.data(), settings_.shape.joints}, cf_spikes_);
  network_->step(mf_spikes_, {cf_spikes_.data(), n_cf});
  decoder_.update(network_->dcn_spikes(), decoded_nm_);
  dcn_raster_->record(network_->dcn_spikes());
  std::copy(decoded_nm_.begin(), decoded_nm_.end(), network_torque_nm_.begin());
}

void CerebellarController::cleanup() {
  worker_.reset();
  network_.reset();
  mf_spikes_.clear();
  cf_spikes_.clear();
  decoded_nm_.clear();
}

const FastCerebellarNetwork* CerebellarController::fast_network() const noexcept {
  settle();
  const auto* e = dynamic_cast<const FastEngine*>(network_.get());
  return e == nullptr ? nullptr : &e->network();
}

const CerebellarNetwork* CerebellarController::reference_network() const noexcept {
  settle();
  const auto* e = dynamic_cast<const ReferenceEngine*>(network_.get());
  return e == nullptr ? nullptr : &e->network();
}

bool CerebellarController::save_state(const std::string& path) const {
  if (!network_) return false;
  settle();
  save_weights(path, settings_.shape, network_->weights(), climbing_.state());
  if (dcn_raster_->enabled()) dcn_raster_->write((std::filesystem::path(path).parent_path() / "dcn_raster.csv").string());
  return true;
}

bool CerebellarController::load_state(const std::string& path) {
  if (!network_) return false;
  settle();
  // A resumed run continues the saved random stream; weights_in (a new run) keeps its own seed.
  const ClimbingFibreState climbing = load_weights(path, settings_.shape, network_->weights());
  if (!climbing.burst_left.empty()) climbing_.restore(climbing);
  return true;
}

}  // namespace purkinje::cerebellar
