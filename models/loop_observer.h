// The observer in the sampled loop (ObserverSpec, simulator.h): per observed coordinate the
// predicted state x̂(k|k−1), the estimate fed back at k and the innovation. The simulator's
// measure phase calls Correct, its hold phase Predict.
#pragma once

#include <Eigen/Dense>
#include <vector>

#include "models/plant.h"
#include "models/simulator.h"

namespace adaptune {

// Checks the observer against the plant; throws std::invalid_argument naming the field.
void ValidateObserver(const ObserverSpec& obs, const Plant& plant, ControlMode mode);

class LoopObserver {
 public:
  explicit LoopObserver(const ObserverSpec& spec);
  int NumAxes() const { return static_cast<int>(spec_.axes.size()); }
  // At instant k: the innovation of the measured positions qm (per plant DOF) and the estimates
  // that replace the observed coordinates' entries of qf, qdf (position, velocity fed back).
  void Correct(long k, const std::vector<double>& qm, std::vector<double>& qf,
               std::vector<double>& qdf);
  // Advances x̂ to k+1 with the held (saturated) command tau.
  void Predict(const std::vector<double>& tau);
  // The estimate fed back at k for observed axis i: component 0 position, 1 velocity.
  const Eigen::VectorXd& Fed(int i) const { return xfed_[i]; }

 private:
  const ObserverSpec& spec_;
  bool filtered_;
  std::vector<Eigen::VectorXd> xhat_, xfed_;
  std::vector<double> innovation_;
};

}  // namespace adaptune
