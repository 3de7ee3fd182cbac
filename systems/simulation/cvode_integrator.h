#pragma once

#include <memory>

#include "systems/simulation/integrator.h"

namespace slung {

/// Options of CvodeIntegrator.
struct CvodeOptions {
  enum class Method { kAdams, kBdf };
  Method method = Method::kAdams;
  double relative_tolerance = 1e-6;
  double absolute_tolerance = 1e-8;
  long max_steps = 100000;     // per call to CVode, between outputs
  double max_step_size = 0.0;  // 0: unlimited
};

/// SUNDIALS CVODE (variable-order, variable-step BDF or Adams), through its C API.
/// Adams uses the fixed-point nonlinear solver; BDF a dense direct linear solver with CVODE's
/// difference-quotient Jacobian. Witness guards are CVODE root functions (CVodeRootInit, with
/// CVodeSetRootDirection); none are registered when there are no guards.
class CvodeIntegrator final : public Integrator {
 public:
  CvodeIntegrator(const System& system, Context* context, CvodeOptions options = {});
  ~CvodeIntegrator() override;

  std::string description() const override;
  const CvodeOptions& options() const { return options_; }

 private:
  struct Impl;
  void DoReset() override;
  double DoStep(double t_target, double t_stop) override;
  void DoSetWitnessGuards() override;
  static int Rhs(double t, void* y, void* ydot, void* user_data);
  static int Roots(double t, void* y, double* g, void* user_data);
  // Ends the step at the pending root: context at (t_root, y), crossed guards marked.
  double FinishAtRoot();

  CvodeOptions options_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace slung
