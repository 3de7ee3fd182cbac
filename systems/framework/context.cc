#include "systems/framework/context.h"

#include <algorithm>
#include <stdexcept>

#include "systems/framework/system.h"

namespace slung {

Context::Context(const System* system, Context* root, Context* parent, int index_in_parent,
                 double* xc_storage, int num_xc)
    : system_(system),
      root_(root == nullptr ? this : root),
      parent_(parent),
      index_in_parent_(index_in_parent),
      xc_(xc_storage),
      num_xc_(num_xc) {
  if (xc_ == nullptr && num_xc_ > 0) {
    owned_xc_ = std::make_unique<double[]>(num_xc_);
    std::fill(owned_xc_.get(), owned_xc_.get() + num_xc_, 0.0);
    xc_ = owned_xc_.get();
  }
}

Context::~Context() = default;

void Context::SetTime(double t) {
  root_->time_ = t;
  Invalidate();
}

void Context::SetContinuousState(const Eigen::Ref<const Eigen::VectorXd>& x) {
  if (x.size() != num_xc_) {
    throw std::invalid_argument("SetContinuousState: '" + system_->name() + "' has " +
                                std::to_string(num_xc_) + " continuous states, got " +
                                std::to_string(x.size()));
  }
  Invalidate();
  std::copy(x.data(), x.data() + num_xc_, xc_);
}

void Context::SetTimeAndContinuousState(double t, const double* x) {
  // Setting the values already held keeps the caches: CVODE evaluates the witness guards at the
  // end of each step, and the invariant check that follows at the same point reuses them.
  if (root_->time_ == t && std::equal(x, x + num_xc_, xc_)) return;
  root_->time_ = t;
  Invalidate();
  std::copy(x, x + num_xc_, xc_);
}

void Context::SetFrom(const Context& other) {
  if (other.system_ != system_) {
    throw std::invalid_argument("Context::SetFrom: contexts of different systems ('" +
                                other.system_->name() + "' into '" + system_->name() + "')");
  }
  if (is_root()) root_->time_ = other.get_time();
  // Subcontexts' continuous states live inside this one's, so one copy covers the tree.
  std::copy(other.xc_, other.xc_ + num_xc_, xc_);
  CopyValuesExceptContinuous(other);
  Invalidate();
}

void Context::CopyValuesExceptContinuous(const Context& other) {
  xd_ = other.xd_;
  params_ = other.params_;
  fixed_inputs_ = other.fixed_inputs_;
  has_fixed_input_ = other.has_fixed_input_;
  for (size_t i = 0; i < children_.size(); ++i) {
    children_[i]->CopyValuesExceptContinuous(*other.children_[i]);
  }
}

}  // namespace slung
