#include "systems/primitives/vector_log_sink.h"

#include <cmath>
#include <limits>
#include <stdexcept>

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

const Context& VectorLogSink::LogContext(const Context& root_context) const {
  if (&root_context.system() == this) return root_context;
  const auto* diagram = dynamic_cast<const Diagram*>(&root_context.system());
  if (diagram == nullptr) ValidateContext(root_context);
  return diagram->GetSubsystemContext(*this, root_context);
}

const TimeSeries& VectorLogSink::FindLog(const Context& root_context) const {
  return GetLog(LogContext(root_context));
}

TimeSeries& VectorLogSink::MutableLog(const Context& root_context) const {
  const Context& context = LogContext(root_context);
  ValidateContext(context);
  return context.get_mutable_recording(0);
}

void VectorLogSink::ReserveLog(const Context& root_context, double end_time) const {
  if (!(end_time >= 0.0)) throw std::invalid_argument("VectorLogSink::ReserveLog: negative time");
  // Samples at k * period for k = 0 .. floor(end_time / period), one spare for rounding.
  const double samples = std::floor(end_time / period_) + 2.0;
  if (samples > std::numeric_limits<int>::max()) return;  // leave growth to the vector
  MutableLog(root_context).Reserve(static_cast<int>(samples));
}

TimeSeries VectorLogSink::TakeLog(const Context& root_context) const {
  TimeSeries& log = MutableLog(root_context);
  TimeSeries taken = std::move(log);
  log = TimeSeries(taken.width(), taken.labels());
  return taken;
}

void VectorLogSink::Record(const Context& context) const {
  context.get_mutable_recording(0).Append(context.get_time(), get_input_port(0).Eval(context));
}

}  // namespace slung
