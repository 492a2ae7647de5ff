// What the controller needs of a network, so it can run either engine: the reference
// (cerebellar_network.hpp) or the fast one (fast_network.hpp), chosen at configure.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <utility>

#include "purkinje/cerebellar/cerebellar_network.hpp"
#include "purkinje/cerebellar/fast_network.hpp"

namespace purkinje::cerebellar {

enum class EngineKind { kFast, kReference };

class CerebellumEngine {
 public:
  virtual ~CerebellumEngine() = default;
  virtual EngineKind kind() const noexcept = 0;
  // RT, as CerebellarNetwork.
  virtual void step(std::span<const std::uint32_t> mf_spikes, std::span<const std::uint32_t> cf_spikes) noexcept = 0;
  virtual void reset_activity() noexcept = 0;
  virtual void set_learning(bool on) noexcept = 0;
  virtual const NetworkShape& shape() const noexcept = 0;
  virtual std::span<float> weights() noexcept = 0;
  virtual std::span<const float> weights() const noexcept = 0;
  virtual const LayerSpikes& last_step_spikes() const noexcept = 0;
  virtual const LayerSpikes& total_spikes() const noexcept = 0;
  virtual std::span<const std::uint8_t> dcn_spikes() const noexcept = 0;
  virtual std::span<const GcSpike> last_gc_spikes() const noexcept = 0;
  virtual std::uint64_t ltd_history_overflows() const noexcept = 0;
};

template <class Network, EngineKind Kind>
class EngineOf final : public CerebellumEngine {
 public:
  template <class... Args>
  explicit EngineOf(Args&&... args) : net_(std::forward<Args>(args)...) {}

  Network& network() noexcept { return net_; }
  const Network& network() const noexcept { return net_; }

  EngineKind kind() const noexcept override { return Kind; }
  void step(std::span<const std::uint32_t> mf, std::span<const std::uint32_t> cf) noexcept override { net_.step(mf, cf); }
  void reset_activity() noexcept override { net_.reset_activity(); }
  void set_learning(bool on) noexcept override { net_.set_learning(on); }
  const NetworkShape& shape() const noexcept override { return net_.shape(); }
  std::span<float> weights() noexcept override { return net_.weights(); }
  std::span<const float> weights() const noexcept override { return net_.weights(); }
  const LayerSpikes& last_step_spikes() const noexcept override { return net_.last_step_spikes(); }
  const LayerSpikes& total_spikes() const noexcept override { return net_.total_spikes(); }
  std::span<const std::uint8_t> dcn_spikes() const noexcept override { return net_.dcn_spikes(); }
  std::span<const GcSpike> last_gc_spikes() const noexcept override { return net_.last_gc_spikes(); }
  std::uint64_t ltd_history_overflows() const noexcept override { return net_.ltd_history_overflows(); }

 private:
  Network net_;
};

using ReferenceEngine = EngineOf<CerebellarNetwork, EngineKind::kReference>;
using FastEngine = EngineOf<FastCerebellarNetwork, EngineKind::kFast>;

// Off-RT.
inline std::unique_ptr<CerebellumEngine> make_engine(EngineKind kind, const NetworkShape& shape,
                                                     const NetworkParams& params) {
  if (kind == EngineKind::kReference) return std::make_unique<ReferenceEngine>(shape, params);
  return std::make_unique<FastEngine>(shape, params);
}

}  // namespace purkinje::cerebellar
