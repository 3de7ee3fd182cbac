#include "systems/framework/cache_entry.h"

#include "systems/framework/leaf_system.h"

namespace slung {

const Eigen::VectorXd& CacheEntry::Eval(const Context& context) const {
  return system_->EvalCacheEntry(context, index_);
}

}  // namespace slung
