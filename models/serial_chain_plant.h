// The serial chain (models/serial_chain.h) as a plant: SerialChainModel<N> is the `Model` of
// MechanicalPlant for an N-joint arm, an instance that carries the chain (static models keep their
// static functions; MechanicalPlant calls both through its model instance). docs/serial_chain.md,
// "The chain as a plant".
//
//   q = joint values q1..qN (rad or m), inputs tau1..tauN (N m or N) on joint j each, outputs
//   q1..qN. Model parameters: the 10 N standard inertial parameters (m_j, mcx_j, ..., Izz_j).
//   Friction per joint: a FrictionSpec; the default is the identification's
//   tau_f = fv qd + fc sign(qd) + fo (Coulomb + viscous + offset, parameters fc_j, fv_j, fo_j,
//   priors from the description, no sign bounds). Actuators: none lagged, saturated at the
//   joint's effort limit when the description gives one.
//
// The plant sizes with an instantiation are listed in plant_registry.h (ChainPlantModels);
// MakeSerialChainPlant rejects other sizes.
#pragma once

#include <Eigen/Dense>
#include <array>
#include <memory>
#include <string>

#include "models/base_parameters.h"
#include "models/plant.h"
#include "models/serial_chain.h"

namespace adaptune {

namespace chain_plant_detail {
CoordinateInfo Coordinate(const SerialChain& chain, int j);
InputInfo Input(const SerialChain& chain, int j);
OutputInfo Output(const SerialChain& chain, int j);
ParameterList ModelParameters(const SerialChain& chain);
PlantOptions DefaultOptions(const SerialChain& chain);
std::string Describe(const SerialChain& chain);
}  // namespace chain_plant_detail

template <int N>
struct SerialChainModel {
  static constexpr int kDof = N, kInputs = N, kOutputs = N;
  static constexpr bool kDiagonalMass = false;
  std::shared_ptr<const SerialChain> chain;  // set by MakeSerialChainPlant

  static const char* Name() { return "serial_chain"; }
  std::string Describe() const { return chain_plant_detail::Describe(*chain); }
  std::array<CoordinateInfo, N> Coordinates() const { return Each(chain_plant_detail::Coordinate); }
  std::array<InputInfo, N> Inputs() const { return Each(chain_plant_detail::Input); }
  std::array<OutputInfo, N> Outputs() const { return Each(chain_plant_detail::Output); }
  ParameterList Parameters() const { return chain_plant_detail::ModelParameters(*chain); }
  PlantOptions DefaultOptions() const { return chain_plant_detail::DefaultOptions(*chain); }

  template <typename T>
  void Dynamics(const T* q, const T* qd, const T* p, Eigen::Matrix<T, N, N>* M,
                Eigen::Matrix<T, N, 1>* h) const {
    Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic> Md;
    chain->MassMatrix(q, p, &Md);
    *M = Md;
    chain->Bias(q, qd, p, h->data());
  }
  template <typename T>
  static void EvalOutputs(const T* q, const T* /*qd*/, const T* /*p*/, T* y) {
    for (int j = 0; j < N; ++j) y[j] = q[j];
  }
  template <typename T>
  static void Feedback(const T* q, const T* qd, const FeedbackOptions&, T* qc, T* qcd) {
    for (int j = 0; j < N; ++j) {
      qc[j] = q[j];
      qcd[j] = qd[j];
    }
  }
  static double TaskScale(int) { return 1.0; }
  static void RestPositions(const double* task_q0, double* q0) {
    for (int j = 0; j < N; ++j) q0[j] = task_q0[j];
  }

 private:
  template <class F>
  auto Each(F f) const {
    std::array<decltype(f(*chain, 0)), N> out;
    for (int j = 0; j < N; ++j) out[j] = f(*chain, j);
    return out;
  }
};

// The plant of `chain` with `options` (empty vectors: the chain's defaults, above). Throws
// std::invalid_argument naming `field` when the chain's joint count has no plant instantiation.
std::unique_ptr<Plant> MakeSerialChainPlant(std::shared_ptr<const SerialChain> chain,
                                            const PlantOptions& options,
                                            const std::string& field = "plant.chain");
// The default options of the chain's plant (friction from the description, effort saturation).
PlantOptions SerialChainPlantOptions(const SerialChain& chain);
// The chain of a serial-chain plant; null for every other plant.
std::shared_ptr<const SerialChain> PlantSerialChain(const Plant& plant);
// Joint counts with a plant instantiation, e.g. "2, 7".
std::string SerialChainPlantSizes();

}  // namespace adaptune
