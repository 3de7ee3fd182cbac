#include "stability/linearization.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>

namespace slung {
namespace {

// The step actually taken: (x + h) − x rounded, so the difference quotient divides by the
// true perturbation.
double RepresentableStep(double x, double relative_step) {
  const double h = relative_step * std::max(1.0, std::abs(x));
  volatile double shifted = x + h;
  return shifted - x;
}

struct Evaluation {
  Eigen::VectorXd xdot;  // selected rows
  Eigen::VectorXd y;     // outputs concatenated
};

class Evaluator {
 public:
  Evaluator(const System& system, const std::vector<int>& rows, bool outputs,
            const std::vector<int>& output_offsets)
      : system_(system),
        rows_(rows),
        outputs_(outputs),
        output_offsets_(output_offsets),
        full_(system.num_continuous_states()) {}

  void operator()(const Context& context, Evaluation* e) {
    system_.CalcTimeDerivatives(context, full_);
    e->xdot.resize(static_cast<Eigen::Index>(rows_.size()));
    for (size_t i = 0; i < rows_.size(); ++i)
      e->xdot(static_cast<Eigen::Index>(i)) = full_(rows_[i]);
    if (!outputs_) return;
    e->y.resize(output_offsets_.back());
    for (int k = 0; k < system_.num_output_ports(); ++k) {
      const auto& port = system_.get_output_port(k);
      e->y.segment(output_offsets_[k], port.size()) = port.Eval(context);
    }
  }

 private:
  const System& system_;
  const std::vector<int>& rows_;
  bool outputs_;
  const std::vector<int>& output_offsets_;
  Eigen::VectorXd full_;
};

}  // namespace

std::vector<int> StateIndicesExcept(int size, const std::vector<int>& held) {
  std::vector<int> keep;
  for (int i = 0; i < size; ++i) {
    if (std::find(held.begin(), held.end(), i) == held.end()) keep.push_back(i);
  }
  return keep;
}

LinearModel Linearize(const System& system, const Context& context,
                      const LinearizationOptions& options) {
  system.ValidateContext(context);
  if (!(options.relative_step > 0.0) || !std::isfinite(options.relative_step)) {
    throw std::invalid_argument("Linearize: relative_step must be positive and finite");
  }
  const int nx = system.num_continuous_states();
  LinearModel model;
  if (options.state_indices.empty()) {
    for (int i = 0; i < nx; ++i) model.state_indices.push_back(i);
  } else {
    model.state_indices = options.state_indices;
    std::vector<char> seen(nx, 0);
    for (int i : model.state_indices) {
      if (i < 0 || i >= nx) {
        throw std::invalid_argument("Linearize: state index " + std::to_string(i) +
                                    " out of range [0, " + std::to_string(nx) + ")");
      }
      if (seen[i]) {
        throw std::invalid_argument("Linearize: state index " + std::to_string(i) + " repeated");
      }
      seen[i] = 1;
    }
  }
  const int n = static_cast<int>(model.state_indices.size());

  // Input and output layouts.
  if (options.inputs && system.num_input_ports() > 0) {
    model.input_offsets.push_back(0);
    for (int k = 0; k < system.num_input_ports(); ++k) {
      model.input_offsets.push_back(model.input_offsets.back() + system.get_input_port(k).size());
    }
  }
  if (options.outputs && system.num_output_ports() > 0) {
    model.output_offsets.push_back(0);
    for (int k = 0; k < system.num_output_ports(); ++k) {
      model.output_offsets.push_back(model.output_offsets.back() +
                                     system.get_output_port(k).size());
    }
  }
  const bool with_outputs = !model.output_offsets.empty();
  const int nu = model.input_offsets.empty() ? 0 : model.input_offsets.back();
  const int ny = with_outputs ? model.output_offsets.back() : 0;

  std::unique_ptr<Context> work = system.CreateDefaultContext();
  work->SetFrom(context);
  const Eigen::VectorXd x_full = context.get_continuous_state();
  model.x0.resize(n);
  for (int i = 0; i < n; ++i) model.x0(i) = x_full(model.state_indices[i]);
  model.u0.resize(nu);
  for (int k = 0; k + 1 < static_cast<int>(model.input_offsets.size()); ++k) {
    model.u0.segment(model.input_offsets[k], system.get_input_port(k).size()) =
        system.get_input_port(k).Eval(context);
  }

  Evaluator evaluate(system, model.state_indices, with_outputs, model.output_offsets);
  Evaluation nominal, plus, minus;
  evaluate(*work, &nominal);
  model.xdot0 = nominal.xdot;
  model.y0 = with_outputs ? nominal.y : Eigen::VectorXd();

  model.a.resize(n, n);
  model.c.resize(ny, n);
  for (int j = 0; j < n; ++j) {
    const int i = model.state_indices[j];
    const double x = x_full(i);
    const double h = RepresentableStep(x, options.relative_step);
    work->get_mutable_continuous_state()(i) = x + h;
    evaluate(*work, &plus);
    work->get_mutable_continuous_state()(i) = x - h;
    evaluate(*work, &minus);
    work->get_mutable_continuous_state()(i) = x;
    model.a.col(j) = (plus.xdot - minus.xdot) / (2.0 * h);
    if (with_outputs) model.c.col(j) = (plus.y - minus.y) / (2.0 * h);
  }

  model.b.resize(n, nu);
  model.d.resize(ny, nu);
  for (int k = 0; k + 1 < static_cast<int>(model.input_offsets.size()); ++k) {
    const InputPort& port = system.get_input_port(k);
    Eigen::VectorXd u = model.u0.segment(model.input_offsets[k], port.size());
    for (int m = 0; m < port.size(); ++m) {
      const double value = u(m);
      const double h = RepresentableStep(value, options.relative_step);
      u(m) = value + h;
      port.FixValue(work.get(), u);
      evaluate(*work, &plus);
      u(m) = value - h;
      port.FixValue(work.get(), u);
      evaluate(*work, &minus);
      u(m) = value;
      port.FixValue(work.get(), u);
      const int column = model.input_offsets[k] + m;
      model.b.col(column) = (plus.xdot - minus.xdot) / (2.0 * h);
      if (with_outputs) model.d.col(column) = (plus.y - minus.y) / (2.0 * h);
    }
  }
  return model;
}

LinearModel ExpressInCoordinates(const LinearModel& model, const Eigen::MatrixXd& basis,
                                 double* invariance_residual) {
  const Eigen::Index n = model.a.rows();
  if (basis.rows() != n || basis.cols() == 0 || basis.cols() > n) {
    throw std::invalid_argument("ExpressInCoordinates: basis must be " + std::to_string(n) +
                                "×k with 1 ≤ k ≤ " + std::to_string(n) + ", got " +
                                std::to_string(basis.rows()) + "×" + std::to_string(basis.cols()));
  }
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(basis);
  if (qr.rank() < basis.cols()) {
    throw std::invalid_argument("ExpressInCoordinates: basis is rank deficient");
  }
  // Φ⁺ M = least-squares solution of Φ X = M.
  LinearModel out = model;
  const Eigen::MatrixXd a_phi = model.a * basis;
  out.a = qr.solve(a_phi);
  // Eigen's triangular solve binds a reference to the null data of a zero-column right-hand
  // side (UBSan reports it), so models without inputs or outputs skip the products.
  out.b =
      model.b.cols() > 0 ? Eigen::MatrixXd(qr.solve(model.b)) : Eigen::MatrixXd(basis.cols(), 0);
  out.c = model.c.rows() > 0 ? Eigen::MatrixXd(model.c * basis) : Eigen::MatrixXd(0, basis.cols());
  out.xdot0 = qr.solve(model.xdot0);
  if (invariance_residual != nullptr) {
    *invariance_residual = (a_phi - basis * out.a).norm() / std::max(1.0, a_phi.norm());
  }
  return out;
}

}  // namespace slung
