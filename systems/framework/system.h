#pragma once

#include <Eigen/Dense>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "systems/framework/context.h"
#include "systems/framework/ports.h"
#include "systems/framework/witness_function.h"

namespace slung {

class LeafSystem;

/// A periodic event of one leaf system, bound to that leaf's context inside a root context.
/// The Simulator collects these once and fires them at t = offset + k * period exactly.
struct PeriodicEvent {
  enum class Kind { kDiscreteUpdate, kPublish };
  Kind kind;
  double period;
  double offset;
  const LeafSystem* system;
  Context* context;  // the leaf's (sub)context
  int index;         // index among the leaf's events of this kind
};

/// A block with declared vector input and output ports and state. A System is immutable once
/// it is built into a Diagram (or used to create a Context); all run-time values live in a
/// separate Context.
class System {
 public:
  System(const System&) = delete;
  System& operator=(const System&) = delete;
  virtual ~System();

  const std::string& name() const { return name_; }
  /// Names the system; only before it is added to a DiagramBuilder.
  void set_name(std::string name);

  int num_input_ports() const { return static_cast<int>(inputs_.size()); }
  int num_output_ports() const { return static_cast<int>(outputs_.size()); }
  // Inline: blocks look their ports up by index on every evaluation.
  const InputPort& get_input_port(int index) const {
    if (index < 0 || index >= num_input_ports()) ThrowNoInputPort(index);
    return *inputs_[index];
  }
  const OutputPort& get_output_port(int index) const {
    if (index < 0 || index >= num_output_ports()) ThrowNoOutputPort(index);
    return *outputs_[index];
  }
  /// Port look-up by name; throws std::out_of_range listing the valid names.
  const InputPort& GetInputPort(const std::string& name) const;
  const OutputPort& GetOutputPort(const std::string& name) const;
  /// The only input (output) port; throws if there is not exactly one.
  const InputPort& get_input_port() const;
  const OutputPort& get_output_port() const;

  int num_continuous_states() const { return num_continuous_states_; }

  /// Creates a context holding this system's default initial values.
  std::unique_ptr<Context> CreateDefaultContext() const;

  /// Writes dx/dt at `context` into `derivatives` (size num_continuous_states()).
  void CalcTimeDerivatives(const Context& context, Eigen::Ref<Eigen::VectorXd> derivatives) const;

  /// Returns "" if the state in `context` is physically valid, else a description of the
  /// violation (e.g. "cable tension negative (-0.3 N)"). Called by the Simulator after each step.
  std::string CheckInvariants(const Context& context) const;

  /// Appends this system's periodic events, bound to the leaf contexts under `context`.
  void CollectPeriodicEvents(Context* context, std::vector<PeriodicEvent>* events) const;
  /// Appends this system's witness functions armed in `context` (all but those declared with an
  /// `armed` condition that is false), bound to the leaf contexts under `context`.
  void CollectWitnessFunctions(Context* context, std::vector<BoundWitness>* witnesses) const;
  /// Appends this system's breakpoints (LeafSystem::DeclareBreakpoint), unsorted.
  void CollectBreakpoints(std::vector<double>* times) const { DoCollectBreakpoints(times); }

  /// Throws std::logic_error unless `context` was created by this system.
  void ValidateContext(const Context& context) const;

 protected:
  explicit System(std::string name);

  const InputPort& AddInputPort(std::string name, int size);
  const OutputPort& AddOutputPort(std::string name, int size, DirectFeedthrough direct_feedthrough);
  void set_num_continuous_states(int n) { num_continuous_states_ = n; }
  // Context initialisation shared by leaves and diagrams.
  std::unique_ptr<Context> MakeContext(Context* root, Context* parent, int index,
                                       double* xc_storage) const;

 private:
  friend class Context;
  friend class Diagram;
  friend class DiagramBuilder;
  friend class InputPort;
  friend class OutputPort;

  [[noreturn]] void ThrowNoInputPort(int index) const;
  [[noreturn]] void ThrowNoOutputPort(int index) const;

  // Builds this system's part of a context tree; `xc_storage` holds its continuous state.
  virtual std::unique_ptr<Context> DoCreateContext(Context* root, Context* parent, int index,
                                                   double* xc_storage) const = 0;
  virtual void DoCalcTimeDerivatives(const Context& context,
                                     Eigen::Ref<Eigen::VectorXd> derivatives) const = 0;
  virtual std::string DoCheckInvariants(const Context& context) const = 0;
  virtual void DoCollectPeriodicEvents(Context* context,
                                       std::vector<PeriodicEvent>* events) const = 0;
  virtual void DoCollectWitnessFunctions(Context* context,
                                         std::vector<BoundWitness>* witnesses) const = 0;
  virtual void DoCollectBreakpoints(std::vector<double>* times) const = 0;
  // Computes (or fetches from cache) output `index` in `context`.
  virtual const Eigen::VectorXd& DoEvalOutput(const Context& context, int index) const = 0;
  // Value of input `port` of child `child` of this (diagram) system.
  virtual const Eigen::VectorXd& DoEvalChildInput(const Context& context, int child,
                                                  int port) const;

  std::string name_;
  std::vector<std::unique_ptr<InputPort>> inputs_;
  std::vector<std::unique_ptr<OutputPort>> outputs_;
  int num_continuous_states_ = 0;
  const void* owner_ = nullptr;  // the builder or diagram that owns this system
};

}  // namespace slung
