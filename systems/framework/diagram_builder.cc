#include "systems/framework/diagram_builder.h"

#include <functional>
#include <map>
#include <set>
#include <stdexcept>
#include <utility>

namespace slung {
namespace {

std::string Describe(const OutputPort& p) {
  return "output '" + p.name() + "' of '" + p.system().name() + "'";
}
std::string Describe(const InputPort& p) {
  return "input '" + p.name() + "' of '" + p.system().name() + "'";
}

}  // namespace

DiagramBuilder::~DiagramBuilder() {
  // Systems rejected as duplicates were released, not owned; nothing else to do.
}

void DiagramBuilder::ThrowIfBuilt(const char* what) const {
  if (built_) {
    throw std::logic_error(std::string(what) + ": the DiagramBuilder was already built");
  }
}

void DiagramBuilder::AddSystemImpl(std::unique_ptr<System> system) {
  ThrowIfBuilt("AddSystem");
  if (system == nullptr) throw std::invalid_argument("AddSystem: null system");
  for (const auto& s : systems_) {
    if (s.get() == system.get()) {
      errors_.push_back("AddSystem: system '" + system->name() + "' was added twice");
      (void)system.release();  // already owned by this builder
      return;
    }
  }
  if (system->owner_ != nullptr) {
    errors_.push_back("AddSystem: system '" + system->name() +
                      "' already belongs to another builder or diagram");
    (void)system.release();  // owned elsewhere
    return;
  }
  system->owner_ = this;
  systems_.push_back(std::move(system));
}

void DiagramBuilder::Connect(const OutputPort& source, const InputPort& destination) {
  ThrowIfBuilt("Connect");
  connections_.push_back({&source, &destination});
}

void DiagramBuilder::Connect(const System& source, const System& destination) {
  Connect(source.get_output_port(), destination.get_input_port());
}

int DiagramBuilder::ExportInput(const InputPort& input, std::string name) {
  ThrowIfBuilt("ExportInput");
  exported_inputs_.push_back({&input, name.empty() ? input.name() : std::move(name)});
  return static_cast<int>(exported_inputs_.size()) - 1;
}

int DiagramBuilder::ExportOutput(const OutputPort& output, std::string name) {
  ThrowIfBuilt("ExportOutput");
  exported_outputs_.push_back({&output, name.empty() ? output.name() : std::move(name)});
  return static_cast<int>(exported_outputs_.size()) - 1;
}

std::unique_ptr<Diagram> DiagramBuilder::Build(std::string name) {
  ThrowIfBuilt("Build");
  built_ = true;
  BuildState b;
  b.errors = errors_;
  for (int i = 0; i < static_cast<int>(systems_.size()); ++i) b.index[systems_[i].get()] = i;
  CheckUniqueSystemNames(&b);
  ResolveConnections(&b);
  ResolveExportedInputs(&b);
  CheckInputsConnected(&b);
  CheckExports(&b);
  // Only a well-formed graph can be searched for cycles.
  if (b.errors.empty()) CheckNoAlgebraicLoop(&b);
  if (!b.errors.empty()) {
    std::string message = b.errors.front();
    for (size_t k = 1; k < b.errors.size(); ++k) message += "\n" + b.errors[k];
    throw std::logic_error(message);
  }
  return AssembleDiagram(std::move(name), &b);
}

bool DiagramBuilder::IsKnown(const System& system, const std::string& where, BuildState* b) const {
  if (b->index.count(&system)) return true;
  b->errors.push_back(where + ": system '" + system.name() + "' was not added to this builder");
  return false;
}

void DiagramBuilder::CheckUniqueSystemNames(BuildState* b) const {
  std::set<std::string> names;
  for (const auto& s : systems_) {
    if (!names.insert(s->name()).second) {
      b->errors.push_back("Build: two systems are named '" + s->name() + "'");
    }
  }
}

void DiagramBuilder::ResolveConnections(BuildState* b) const {
  b->sources.resize(systems_.size());
  for (size_t i = 0; i < systems_.size(); ++i) {
    b->sources[i].resize(systems_[i]->num_input_ports());
  }
  for (const auto& c : connections_) {
    const bool ok_src = IsKnown(c.source->system(), "Connect", b);
    const bool ok_dst = IsKnown(c.destination->system(), "Connect", b);
    if (!ok_src || !ok_dst) continue;
    if (c.source->size() != c.destination->size()) {
      b->errors.push_back("Connect: size mismatch: " + Describe(*c.source) + " (" +
                          std::to_string(c.source->size()) + ") -> " + Describe(*c.destination) +
                          " (" + std::to_string(c.destination->size()) + ")");
    }
    auto& slot = b->sources[b->index[&c.destination->system()]][c.destination->index()];
    if (slot.system != -1 || slot.port != -1) {
      b->errors.push_back("Connect: " + Describe(*c.destination) + " is connected twice");
      continue;
    }
    slot = {b->index[&c.source->system()], c.source->index()};
  }
}

void DiagramBuilder::ResolveExportedInputs(BuildState* b) const {
  for (int k = 0; k < static_cast<int>(exported_inputs_.size()); ++k) {
    const InputPort& p = *exported_inputs_[k].port;
    if (!IsKnown(p.system(), "ExportInput", b)) continue;
    auto& slot = b->sources[b->index[&p.system()]][p.index()];
    if (slot.system != -1 || slot.port != -1) {
      b->errors.push_back("ExportInput: " + Describe(p) + " is already connected or exported");
      continue;
    }
    slot = {-1, k};
  }
}

void DiagramBuilder::CheckInputsConnected(BuildState* b) const {
  for (size_t i = 0; i < systems_.size(); ++i) {
    for (int j = 0; j < systems_[i]->num_input_ports(); ++j) {
      if (b->sources[i][j].system == -1 && b->sources[i][j].port == -1) {
        b->errors.push_back("Build: " + Describe(systems_[i]->get_input_port(j)) +
                            " is neither connected nor exported");
      }
    }
  }
}

void DiagramBuilder::CheckExports(BuildState* b) const {
  for (const auto& e : exported_outputs_) IsKnown(e.port->system(), "ExportOutput", b);
  std::set<std::string> input_names, output_names;
  for (const auto& e : exported_inputs_) {
    if (!input_names.insert(e.name).second) {
      b->errors.push_back("ExportInput: two diagram inputs are named '" + e.name + "'");
    }
  }
  for (const auto& e : exported_outputs_) {
    if (!output_names.insert(e.name).second) {
      b->errors.push_back("ExportOutput: two diagram outputs are named '" + e.name + "'");
    }
  }
}

// Nodes are output ports; an edge o1 -> o2 means o2 depends directly on o1 (o1 feeds an input
// of o2's system and o2 is direct-feedthrough). A cycle is reported from its first port round.
void DiagramBuilder::CheckNoAlgebraicLoop(BuildState* b) const {
  const auto& sources = b->sources;
  std::vector<std::vector<int>> first(systems_.size());
  int n = 0;
  for (size_t i = 0; i < systems_.size(); ++i) {
    first[i].resize(systems_[i]->num_output_ports());
    for (auto& f : first[i]) f = n++;
  }
  std::vector<const OutputPort*> node_port(n);
  for (size_t i = 0; i < systems_.size(); ++i) {
    for (int j = 0; j < systems_[i]->num_output_ports(); ++j) {
      node_port[first[i][j]] = &systems_[i]->get_output_port(j);
    }
  }
  std::vector<std::vector<std::pair<int, const InputPort*>>> edges(n);
  for (size_t i = 0; i < systems_.size(); ++i) {
    for (int j = 0; j < systems_[i]->num_input_ports(); ++j) {
      const auto& src = sources[i][j];
      if (src.system < 0) continue;
      for (int k = 0; k < systems_[i]->num_output_ports(); ++k) {
        if (systems_[i]->get_output_port(k).direct_feedthrough()) {
          edges[first[src.system][src.port]].push_back(
              {first[i][k], &systems_[i]->get_input_port(j)});
        }
      }
    }
  }
  std::vector<int> state(n, 0);  // 0 unvisited, 1 on stack, 2 done
  std::vector<std::pair<int, const InputPort*>> stack;
  std::string cycle;
  std::function<bool(int)> dfs = [&](int u) {
    state[u] = 1;
    for (const auto& [v, via] : edges[u]) {
      stack.push_back({v, via});
      if (state[v] == 1) {
        size_t start = 0;
        while (stack[start].first != v) ++start;
        cycle = Describe(*node_port[v]);
        for (size_t k = start + 1; k < stack.size(); ++k) {
          cycle +=
              " -> " + Describe(*stack[k].second) + " -> " + Describe(*node_port[stack[k].first]);
        }
        return true;
      }
      if (state[v] == 0 && dfs(v)) return true;
      stack.pop_back();
    }
    state[u] = 2;
    return false;
  };
  for (int u = 0; u < n && cycle.empty(); ++u) {
    if (state[u] == 0) {
      stack.clear();
      stack.push_back({u, nullptr});
      dfs(u);
    }
  }
  if (!cycle.empty()) b->errors.push_back("Build: algebraic loop: " + cycle);
}

std::unique_ptr<Diagram> DiagramBuilder::AssembleDiagram(std::string name, BuildState* b) {
  auto diagram = std::unique_ptr<Diagram>(new Diagram(std::move(name)));
  int offset = 0;
  for (auto& s : systems_) {
    diagram->xc_offsets_.push_back(offset);
    offset += s->num_continuous_states();
    s->owner_ = diagram.get();
  }
  diagram->set_num_continuous_states(offset);
  for (const auto& e : exported_inputs_) diagram->AddInputPort(e.name, e.port->size());
  // A diagram output is direct-feedthrough if it depends on any exported input.
  for (const auto& e : exported_outputs_) {
    bool feedthrough = false;
    std::set<std::pair<int, int>> seen;
    std::function<bool(int, int)> depends = [&](int sys, int port) {
      if (!seen.insert({sys, port}).second) return false;
      const OutputPort& p = systems_[sys]->get_output_port(port);
      if (!p.direct_feedthrough()) return false;
      for (const auto& src : b->sources[sys]) {
        if (src.system < 0) return true;
        if (depends(src.system, src.port)) return true;
      }
      return false;
    };
    feedthrough = depends(b->index[&e.port->system()], e.port->index());
    diagram->AddOutputPort(e.name, e.port->size(),
                           feedthrough ? DirectFeedthrough::kYes : DirectFeedthrough::kNo);
    diagram->output_sources_.push_back({b->index[&e.port->system()], e.port->index()});
  }
  diagram->input_sources_ = std::move(b->sources);
  diagram->systems_ = std::move(systems_);
  return diagram;
}

}  // namespace slung
