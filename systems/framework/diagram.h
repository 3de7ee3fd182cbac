#pragma once

#include <memory>
#include <string>
#include <vector>

#include "systems/framework/system.h"

namespace slung {

/// A System made of subsystems wired together by a DiagramBuilder. Its continuous state is the
/// concatenation of its subsystems' continuous states, in the order they were added.
class Diagram final : public System {
 public:
  ~Diagram() override;

  int num_subsystems() const { return static_cast<int>(systems_.size()); }
  const System& subsystem(int i) const { return *systems_[i]; }
  /// Throws std::out_of_range naming the missing system.
  const System& GetSubsystemByName(const std::string& name) const;
  /// Index of `system` among the subsystems; throws if it is not one.
  int GetSubsystemIndex(const System& system) const;

  /// The context of `system` (a direct or nested subsystem) inside this diagram's `context`.
  const Context& GetSubsystemContext(const System& system, const Context& context) const;
  Context& GetMutableSubsystemContext(const System& system, Context* context) const;

  /// Offset of subsystem `i`'s continuous state in this diagram's continuous state vector.
  int continuous_state_offset(int i) const { return xc_offsets_[i]; }

 private:
  friend class DiagramBuilder;

  struct InputSource {
    int system = -1;  // -1: exported diagram input `port`
    int port = -1;
  };
  struct OutputSource {
    int system;
    int port;
  };

  explicit Diagram(std::string name);

  // The context of `system` below this diagram inside `context` (this diagram's); null if
  // `system` is not below it.
  const Context* FindContext(const System& system, const Context& context) const;

  std::unique_ptr<Context> DoCreateContext(Context* root, Context* parent, int index,
                                           double* xc_storage) const final;
  void DoCalcTimeDerivatives(const Context& context,
                             Eigen::Ref<Eigen::VectorXd> derivatives) const final;
  std::string DoCheckInvariants(const Context& context) const final;
  void DoCollectPeriodicEvents(Context* context, std::vector<PeriodicEvent>* events) const final;
  void DoCollectWitnessFunctions(Context* context,
                                 std::vector<BoundWitness>* witnesses) const final;
  void DoCollectBreakpoints(std::vector<double>* times) const final;
  const Eigen::VectorXd& DoEvalOutput(const Context& context, int index) const final;
  const Eigen::VectorXd& DoEvalChildInput(const Context& context, int child, int port) const final;

  std::vector<std::unique_ptr<System>> systems_;
  std::vector<int> xc_offsets_;
  std::vector<std::vector<InputSource>> input_sources_;  // [system][input port]
  std::vector<OutputSource> output_sources_;             // [diagram output]
};

}  // namespace slung
