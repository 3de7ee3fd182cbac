#pragma once

#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "systems/framework/diagram.h"

namespace slung {

/// Assembles a Diagram. Single use: after Build() the builder is spent.
///
/// Wiring is checked in Build(), which throws std::logic_error with one line per problem,
/// naming the systems and ports: systems added twice or belonging to another builder,
/// duplicate system names, size mismatches, inputs connected twice, inputs neither connected
/// nor exported, duplicate exported names, and (when all else is sound) algebraic loops
/// (cycles through direct-feedthrough ports; the message lists the cycle).
class DiagramBuilder {
 public:
  DiagramBuilder() = default;
  DiagramBuilder(const DiagramBuilder&) = delete;
  DiagramBuilder& operator=(const DiagramBuilder&) = delete;
  ~DiagramBuilder();

  /// Takes ownership of `system` and returns a pointer to it for wiring.
  template <class S>
  S* AddSystem(std::unique_ptr<S> system) {
    S* raw = system.get();
    AddSystemImpl(std::unique_ptr<System>(system.release()));
    return raw;
  }
  template <class S, class... Args>
  S* AddSystem(Args&&... args) {
    return AddSystem(std::make_unique<S>(std::forward<Args>(args)...));
  }

  void Connect(const OutputPort& source, const InputPort& destination);
  /// Connects the only output of `source` to the only input of `destination`.
  void Connect(const System& source, const System& destination);
  /// Makes `input` an input of the diagram; returns the diagram port index.
  int ExportInput(const InputPort& input, std::string name = "");
  /// Makes `output` an output of the diagram; returns the diagram port index.
  int ExportOutput(const OutputPort& output, std::string name = "");

  std::unique_ptr<Diagram> Build(std::string name = "diagram");

 private:
  // What Build() has found so far: system indices, the source of every subsystem input,
  // and the problems in the order they are reported.
  struct BuildState {
    std::map<const System*, int> index;
    std::vector<std::vector<Diagram::InputSource>> sources;  // [system][input port]
    std::vector<std::string> errors;
  };

  void AddSystemImpl(std::unique_ptr<System> system);
  void ThrowIfBuilt(const char* what) const;

  // The checks of Build(), in order; each appends its problems to b->errors.
  // False (and an error naming `where`) if `system` was not added to this builder.
  bool IsKnown(const System& system, const std::string& where, BuildState* b) const;
  void CheckUniqueSystemNames(BuildState* b) const;
  // Fills b->sources from Connect(); checks sizes and inputs connected twice.
  void ResolveConnections(BuildState* b) const;
  // Adds the exported inputs to b->sources; checks they are not also connected.
  void ResolveExportedInputs(BuildState* b) const;
  void CheckInputsConnected(BuildState* b) const;
  // Exported outputs belong to this builder; exported names are unique.
  void CheckExports(BuildState* b) const;
  void CheckNoAlgebraicLoop(BuildState* b) const;
  // Moves the systems and the resolved wiring into a new Diagram.
  std::unique_ptr<Diagram> AssembleDiagram(std::string name, BuildState* b);

  struct Connection {
    const OutputPort* source;
    const InputPort* destination;
  };
  struct ExportedInput {
    const InputPort* port;
    std::string name;
  };
  struct ExportedOutput {
    const OutputPort* port;
    std::string name;
  };

  bool built_ = false;
  std::vector<std::unique_ptr<System>> systems_;
  std::vector<Connection> connections_;
  std::vector<ExportedInput> exported_inputs_;
  std::vector<ExportedOutput> exported_outputs_;
  std::vector<std::string> errors_;  // found while adding, reported by Build()
};

}  // namespace slung
