#include "models/loop_observer.h"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace adaptune {
namespace {

[[noreturn]] void Fail(const std::string& field, double value, const std::string& rule) {
  std::ostringstream os;
  os << field << " = " << value << "; expected " << rule;
  throw std::invalid_argument(os.str());
}

}  // namespace

// Checks the observer against the plant; throws std::invalid_argument naming the field.
void ValidateObserver(const ObserverSpec& obs, const Plant& plant, ControlMode mode) {
  if (mode != ControlMode::kSampled)
    throw std::invalid_argument(
        "observer: runs at the control instants; expected sampling.mode = sampled");
  std::vector<bool> seen(plant.NumDof(), false);
  for (std::size_t i = 0; i < obs.axes.size(); ++i) {
    const AxisObserverSpec& ax = obs.axes[i];
    const std::string f = "observer.axes[" + std::to_string(i) + "]";
    if (ax.dof < 0 || ax.dof >= plant.NumDof())
      Fail(f + ".dof", ax.dof, "a coordinate index in [0, " + std::to_string(plant.NumDof()) + ")");
    if (seen[ax.dof]) Fail(f + ".dof", ax.dof, "each coordinate observed once");
    seen[ax.dof] = true;
    if (ax.input < 0 || ax.input >= plant.NumInputs())
      Fail(f + ".input", ax.input,
           "an input index in [0, " + std::to_string(plant.NumInputs()) + ")");
    const Eigen::Index ns = ax.A.rows();
    auto size_rule = [&](const std::string& what, Eigen::Index got, const std::string& want) {
      throw std::invalid_argument(f + "." + what + ": size " + std::to_string(got) + "; expected " +
                                  want);
    };
    if (ns < 2 || ax.A.cols() != ns) size_rule("A", ax.A.cols(), "square, at least 2 x 2");
    if (ax.B.size() != ns) size_rule("B", ax.B.size(), std::to_string(ns) + " (rows of A)");
    if (ax.C.size() != ns) size_rule("C", ax.C.size(), std::to_string(ns) + " (rows of A)");
    const bool filtered = obs.estimate == ObserverSpec::Estimate::kFiltered;
    const Eigen::VectorXd& gain = filtered ? ax.L : ax.K;
    if (gain.size() != ns)
      size_rule(filtered ? "L" : "K", gain.size(), std::to_string(ns) + " (rows of A)");
    if (!ax.A.allFinite() || !ax.B.allFinite() || !ax.C.allFinite() || !gain.allFinite())
      throw std::invalid_argument(f + ": A, B, C and the gain must be finite");
    if (!(ax.coulomb >= 0) || !std::isfinite(ax.coulomb)) Fail(f + ".coulomb", ax.coulomb, ">= 0");
    if (!ax.initial_estimate.empty() && static_cast<Eigen::Index>(ax.initial_estimate.size()) != ns)
      size_rule("initial_estimate", static_cast<Eigen::Index>(ax.initial_estimate.size()),
                std::to_string(ns) + " values or none");
  }
}

LoopObserver::LoopObserver(const ObserverSpec& spec)
    : spec_(spec),
      filtered_(spec.estimate == ObserverSpec::Estimate::kFiltered),
      xhat_(spec.axes.size()),
      xfed_(spec.axes.size()),
      innovation_(spec.axes.size(), 0.0) {
  for (std::size_t i = 0; i < spec.axes.size(); ++i) {
    const auto& ax = spec.axes[i];
    xhat_[i].resize(ax.A.rows());
    if (!ax.initial_estimate.empty())
      xhat_[i] = Eigen::Map<const Eigen::VectorXd>(ax.initial_estimate.data(), ax.A.rows());
    xfed_[i].resize(ax.A.rows());
  }
}

void LoopObserver::Correct(long k, const std::vector<double>& qm, std::vector<double>& qf,
                           std::vector<double>& qdf) {
  for (int i = 0; i < NumAxes(); ++i) {
    const auto& ax = spec_.axes[i];
    const double yk = qm[ax.dof];
    if (k == 0 && ax.initial_estimate.empty()) {
      xhat_[i].setZero();
      xhat_[i](0) = yk;
    }
    innovation_[i] = yk - ax.C.dot(xhat_[i]);
    if (filtered_)
      xfed_[i] = xhat_[i] + ax.L * innovation_[i];
    else
      xfed_[i] = xhat_[i];
    qf[ax.dof] = xfed_[i](0);
    qdf[ax.dof] = xfed_[i](1);
  }
}

void LoopObserver::Predict(const std::vector<double>& tau) {
  for (int i = 0; i < NumAxes(); ++i) {
    const auto& ax = spec_.axes[i];
    const double v = xfed_[i](1);
    const double u = tau[ax.input] - ax.coulomb * (v > 0 ? 1.0 : (v < 0 ? -1.0 : 0.0));
    if (filtered_)
      xhat_[i] = ax.A * xfed_[i] + ax.B * u;
    else
      xhat_[i] = ax.A * xhat_[i] + ax.B * u + ax.K * innovation_[i];
  }
}

}  // namespace adaptune
