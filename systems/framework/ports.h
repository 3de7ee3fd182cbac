#pragma once

#include <Eigen/Dense>
#include <string>

namespace slung {

class Context;
class System;

/// Whether an output may depend on its system's inputs at the same instant. DiagramBuilder
/// finds algebraic loops through the kYes outputs; a kNo output (a function of time, state
/// and parameters only) breaks any cycle it is on.
enum class DirectFeedthrough { kNo, kYes };

/// A vector-valued input of a System. Its value comes from the output it is connected to in a
/// Diagram, from the enclosing diagram's exported input, or from a value fixed in the Context.
class InputPort {
 public:
  InputPort(const System* system, int index, std::string name, int size)
      : system_(system), index_(index), name_(std::move(name)), size_(size) {}
  InputPort(const InputPort&) = delete;
  InputPort& operator=(const InputPort&) = delete;

  const System& system() const { return *system_; }
  int index() const { return index_; }
  const std::string& name() const { return name_; }
  int size() const { return size_; }

  /// The port's value in `context` (which must belong to system()).
  const Eigen::VectorXd& Eval(const Context& context) const;
  /// Fixes the port's value in `context`, e.g. to test one system alone.
  void FixValue(Context* context, const Eigen::Ref<const Eigen::VectorXd>& value) const;
  void FixValue(Context* context, double value) const {
    FixValue(context, Eigen::VectorXd::Constant(1, value));
  }

 private:
  const System* system_;
  int index_;
  std::string name_;
  int size_;
};

/// A vector-valued output of a System, computed on demand from the Context and cached there
/// until the time, state, parameters or fixed inputs change.
class OutputPort {
 public:
  OutputPort(const System* system, int index, std::string name, int size,
             DirectFeedthrough direct_feedthrough)
      : system_(system),
        index_(index),
        name_(std::move(name)),
        size_(size),
        direct_feedthrough_(direct_feedthrough) {}
  OutputPort(const OutputPort&) = delete;
  OutputPort& operator=(const OutputPort&) = delete;

  const System& system() const { return *system_; }
  int index() const { return index_; }
  const std::string& name() const { return name_; }
  int size() const { return size_; }
  /// True if the value may depend on the system's inputs at the same instant.
  bool direct_feedthrough() const { return direct_feedthrough_ == DirectFeedthrough::kYes; }

  /// The port's value in `context` (which must belong to system()).
  const Eigen::VectorXd& Eval(const Context& context) const;

 private:
  friend class DiagramBuilder;
  const System* system_;
  int index_;
  std::string name_;
  int size_;
  DirectFeedthrough direct_feedthrough_;
};

}  // namespace slung
