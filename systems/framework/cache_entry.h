#pragma once

#include <Eigen/Dense>
#include <string>

namespace slung {

class Context;
class LeafSystem;

/// A vector value a LeafSystem computes from its context for its own use (e.g. one evaluation
/// of a control law that several outputs slice), kept in the context like an output value:
/// computed at most once between two mutations of the context (time, state, parameters, fixed
/// inputs) and invalidated exactly when the output values are. Declared with
/// LeafSystem::DeclareCacheEntry; evaluating it does not allocate.
class CacheEntry {
 public:
  CacheEntry(const LeafSystem* system, int index, std::string description, int size)
      : system_(system), index_(index), description_(std::move(description)), size_(size) {}
  CacheEntry(const CacheEntry&) = delete;
  CacheEntry& operator=(const CacheEntry&) = delete;

  const LeafSystem& system() const { return *system_; }
  /// Index among the leaf's cache entries.
  int cache_index() const { return index_; }
  const std::string& description() const { return description_; }
  int size() const { return size_; }

  /// The value in `context` (which must belong to system()), computed if stale.
  const Eigen::VectorXd& Eval(const Context& context) const;

 private:
  const LeafSystem* system_;
  int index_;
  std::string description_;
  int size_;
};

}  // namespace slung
