#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "systems/framework/time_series.h"

namespace slung {

class LeafSystem;
class System;

/// All run-time values of a System: time, continuous state, discrete state, numeric
/// parameters and fixed input values. A Diagram's context holds one subcontext per subsystem,
/// and the whole diagram's continuous state is one contiguous vector owned by the root.
///
/// Output values and cache entries are cached here; any mutation through this class invalidates
/// every cache in the tree (a counter in the root, so invalidation is O(1) and allocation-free).
class Context {
 public:
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;
  ~Context();

  /// The system this context was created by.
  const System& system() const { return *system_; }

  double get_time() const { return root_->time_; }
  void SetTime(double t);

  int num_continuous_states() const { return num_xc_; }
  Eigen::Map<const Eigen::VectorXd> get_continuous_state() const {
    return Eigen::Map<const Eigen::VectorXd>(xc_, num_xc_);
  }
  Eigen::Map<Eigen::VectorXd> get_mutable_continuous_state() {
    Invalidate();
    return Eigen::Map<Eigen::VectorXd>(xc_, num_xc_);
  }
  void SetContinuousState(const Eigen::Ref<const Eigen::VectorXd>& x);
  /// Sets time and the whole continuous state at once (the integrator's path; no allocation).
  /// A no-op, caches kept, when both already hold these values.
  void SetTimeAndContinuousState(double t, const double* x);

  /// Discrete state of a leaf system (empty for diagrams).
  const Eigen::VectorXd& get_discrete_state() const { return xd_; }
  Eigen::VectorXd& get_mutable_discrete_state() {
    Invalidate();
    return xd_;
  }

  /// Numeric parameters of a leaf system (empty for diagrams).
  const Eigen::VectorXd& get_numeric_parameters() const { return params_; }
  Eigen::VectorXd& get_mutable_numeric_parameters() {
    Invalidate();
    return params_;
  }

  int num_subcontexts() const { return static_cast<int>(children_.size()); }
  const Context& subcontext(int i) const { return *children_[i]; }
  Context& mutable_subcontext(int i) { return *children_[i]; }
  bool is_root() const { return parent_ == nullptr; }

  /// Storage for a leaf's recordings (e.g. VectorLogSink). Recording does not change the
  /// system's evolution, so it is writable through a const context, like a cache.
  TimeSeries& get_mutable_recording(int i) const { return recordings_[i]; }
  const TimeSeries& get_recording(int i) const { return recordings_[i]; }

  /// Copies time, state, parameters and fixed inputs of `other` (same system) into this.
  void SetFrom(const Context& other);

  /// Marks all cached outputs in the tree stale.
  void Invalidate() { ++root_->epoch_; }
  /// Counts mutations anywhere in the tree (time, state, parameters, fixed inputs). The
  /// Simulator compares it across AdvanceTo calls to notice changes made by the caller.
  int64_t change_count() const { return root_->epoch_; }

 private:
  friend class System;
  friend class LeafSystem;
  friend class Diagram;
  friend class InputPort;
  friend class OutputPort;

  void CopyValuesExceptContinuous(const Context& other);

  // Where an input of this context's system reads its value when no value is fixed: the leaf
  // output it is connected to, found once when the enclosing diagram's context is created, so
  // that an evaluation follows one pointer instead of walking the diagram (null `system`: an
  // input exported by the parent diagram, looked up through it).
  struct InputSource {
    const LeafSystem* system = nullptr;
    const Context* context = nullptr;
    int port = -1;
  };

  Context(const System* system, Context* root, Context* parent, int index_in_parent,
          double* xc_storage, int num_xc);

  const System* system_;
  Context* root_;
  Context* parent_;
  int index_in_parent_;

  // Root only.
  double time_ = 0.0;
  int64_t epoch_ = 0;
  std::unique_ptr<double[]> owned_xc_;

  double* xc_;
  int num_xc_;
  Eigen::VectorXd xd_;
  Eigen::VectorXd params_;
  std::vector<Eigen::VectorXd> fixed_inputs_;
  std::vector<char> has_fixed_input_;
  std::vector<InputSource> input_sources_;  // [input port], set by Diagram::DoCreateContext
  mutable std::vector<Eigen::VectorXd> output_cache_;
  mutable std::vector<int64_t> output_epoch_;
  // A leaf's cache entries, stamped with the epoch like the outputs.
  mutable std::vector<Eigen::VectorXd> cache_values_;
  mutable std::vector<int64_t> cache_epoch_;
  mutable std::vector<TimeSeries> recordings_;
  std::vector<std::unique_ptr<Context>> children_;
};

}  // namespace slung
