#include "systems/framework/diagram.h"

#include <stdexcept>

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

bool Diagram::FindPath(const System& system, std::vector<int>* path) const {
  for (int i = 0; i < num_subsystems(); ++i) {
    if (systems_[i].get() == &system) {
      path->push_back(i);
      return true;
    }
    if (const auto* d = dynamic_cast<const Diagram*>(systems_[i].get())) {
      path->push_back(i);
      if (d->FindPath(system, path)) return true;
      path->pop_back();
    }
  }
  return false;
}

const Context& Diagram::GetSubsystemContext(const System& system, const Context& context) const {
  ValidateContext(context);
  if (&system == this) return context;
  std::vector<int> path;
  if (!FindPath(system, &path)) {
    throw std::out_of_range("'" + system.name() + "' is not inside diagram '" + name() + "'");
  }
  const Context* c = &context;
  for (int i : path) c = &c->subcontext(i);
  return *c;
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
