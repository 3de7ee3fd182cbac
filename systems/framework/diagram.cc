#include "systems/framework/diagram.h"

#include <stdexcept>

#include "systems/framework/leaf_system.h"

namespace slung {

Diagram::Diagram(std::string name) : System(std::move(name)) {}
Diagram::~Diagram() = default;

const System& Diagram::GetSubsystemByName(const std::string& name) const {
  for (const auto& s : systems_) {
    if (s->name() == name) return *s;
  }
  std::string names;
  for (const auto& s : systems_) names += (names.empty() ? "'" : ", '") + s->name() + "'";
  throw std::out_of_range("diagram '" + this->name() + "' has no subsystem '" + name +
                          "'; its subsystems are: " + names);
}

int Diagram::GetSubsystemIndex(const System& system) const {
  for (int i = 0; i < num_subsystems(); ++i) {
    if (systems_[i].get() == &system) return i;
  }
  throw std::out_of_range("'" + system.name() + "' is not a subsystem of diagram '" + name() + "'");
}

const Context* Diagram::FindContext(const System& system, const Context& context) const {
  for (int i = 0; i < num_subsystems(); ++i) {
    if (systems_[i].get() == &system) return &context.subcontext(i);
    if (const auto* d = dynamic_cast<const Diagram*>(systems_[i].get())) {
      if (const Context* found = d->FindContext(system, context.subcontext(i))) return found;
    }
  }
  return nullptr;
}

const Context& Diagram::GetSubsystemContext(const System& system, const Context& context) const {
  ValidateContext(context);
  if (&system == this) return context;
  // No path vector: monitors call this at every step, which must not allocate.
  const Context* found = FindContext(system, context);
  if (found == nullptr) {
    throw std::out_of_range("'" + system.name() + "' is not inside diagram '" + name() + "'");
  }
  return *found;
}

Context& Diagram::GetMutableSubsystemContext(const System& system, Context* context) const {
  return const_cast<Context&>(GetSubsystemContext(system, *context));
}

std::unique_ptr<Context> Diagram::DoCreateContext(Context* root, Context* parent, int index,
                                                  double* xc_storage) const {
  auto c = MakeContext(root, parent, index, xc_storage);
  Context* r = (root == nullptr) ? c.get() : root;
  for (int i = 0; i < num_subsystems(); ++i) {
    c->children_.push_back(systems_[i]->DoCreateContext(r, c.get(), i, c->xc_ + xc_offsets_[i]));
  }
  // Each input connected to a sibling reads that sibling's output, or through a sibling diagram
  // the leaf output it exports: found here once rather than on every evaluation.
  for (int i = 0; i < num_subsystems(); ++i) {
    for (size_t j = 0; j < input_sources_[i].size(); ++j) {
      const InputSource& src = input_sources_[i][j];
      if (src.system < 0) continue;  // the diagram's own input: looked up through it
      const System* system = systems_[src.system].get();
      const Context* context = c->children_[src.system].get();
      int port = src.port;
      while (const auto* d = dynamic_cast<const Diagram*>(system)) {
        const OutputSource& out = d->output_sources_[port];
        context = context->children_[out.system].get();
        system = d->systems_[out.system].get();
        port = out.port;
      }
      c->children_[i]->input_sources_[j] = {static_cast<const LeafSystem*>(system), context, port};
    }
  }
  return c;
}

void Diagram::DoCalcTimeDerivatives(const Context& context,
                                    Eigen::Ref<Eigen::VectorXd> derivatives) const {
  for (int i = 0; i < num_subsystems(); ++i) {
    const int n = systems_[i]->num_continuous_states();
    if (n == 0) continue;
    systems_[i]->DoCalcTimeDerivatives(context.subcontext(i),
                                       derivatives.segment(xc_offsets_[i], n));
  }
}

std::string Diagram::DoCheckInvariants(const Context& context) const {
  for (int i = 0; i < num_subsystems(); ++i) {
    std::string problem = systems_[i]->DoCheckInvariants(context.subcontext(i));
    if (!problem.empty()) return "'" + systems_[i]->name() + "': " + problem;
  }
  return {};
}

void Diagram::DoCollectPeriodicEvents(Context* context, std::vector<PeriodicEvent>* events) const {
  for (int i = 0; i < num_subsystems(); ++i) {
    systems_[i]->DoCollectPeriodicEvents(&context->mutable_subcontext(i), events);
  }
}

void Diagram::DoCollectWitnessFunctions(Context* context,
                                        std::vector<BoundWitness>* witnesses) const {
  for (int i = 0; i < num_subsystems(); ++i) {
    systems_[i]->DoCollectWitnessFunctions(&context->mutable_subcontext(i), witnesses);
  }
}

void Diagram::DoCollectBreakpoints(std::vector<double>* times) const {
  for (const auto& system : systems_) system->DoCollectBreakpoints(times);
}

const Eigen::VectorXd& Diagram::DoEvalOutput(const Context& context, int index) const {
  const OutputSource& src = output_sources_[index];
  return systems_[src.system]->DoEvalOutput(context.subcontext(src.system), src.port);
}

const Eigen::VectorXd& Diagram::DoEvalChildInput(const Context& context, int child,
                                                 int port) const {
  const InputSource& src = input_sources_[child][port];
  if (src.system >= 0) {
    return systems_[src.system]->DoEvalOutput(context.subcontext(src.system), src.port);
  }
  return get_input_port(src.port).Eval(context);
}

}  // namespace slung
