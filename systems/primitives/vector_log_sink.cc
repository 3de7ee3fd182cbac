#include "systems/primitives/vector_log_sink.h"

#include "systems/framework/diagram.h"

namespace slung {

VectorLogSink::VectorLogSink(int size, double period, std::vector<std::string> labels,
                             std::string name)
    : LeafSystem(std::move(name)), period_(period) {
  DeclareVectorInputPort("u", size);
  DeclareRecording(size, std::move(labels));
  DeclarePeriodicPublishEvent(period, 0.0, &VectorLogSink::Record);
}

const TimeSeries& VectorLogSink::GetLog(const Context& context) const {
  ValidateContext(context);
  return context.get_recording(0);
}

const TimeSeries& VectorLogSink::FindLog(const Context& root_context) const {
  if (&root_context.system() == this) return GetLog(root_context);
  const auto* diagram = dynamic_cast<const Diagram*>(&root_context.system());
  if (diagram == nullptr) ValidateContext(root_context);
  return GetLog(diagram->GetSubsystemContext(*this, root_context));
}

void VectorLogSink::Record(const Context& context) const {
  context.get_mutable_recording(0).Append(context.get_time(), get_input_port(0).Eval(context));
}

}  // namespace slung
