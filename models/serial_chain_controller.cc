#include "models/serial_chain_controller.h"

#include <stdexcept>

namespace adaptune {
namespace {

class SerialChainSlotineLi final : public Controller {
 public:
  SerialChainSlotineLi(const SlotineLiOptions& o,
                       std::shared_ptr<const SerialChainControllerModel> model,
                       const std::string& field)
      : options_(o), model_(std::move(model)) {
    ParameterList info = model_->parameters;
    CheckSlotineLiOptions(o, model_->NumAxes(), Name(), field, &info);
    states_ = EstimateStates(info);
  }
  std::string Family() const override { return options_.adapt ? "slotine_li" : "pd"; }
  std::string Name() const override { return "serial_chain"; }
  int NumAxes() const override { return model_->NumAxes(); }
  const ControllerSignalList& ContinuousStates() const override { return states_; }
  std::vector<double> InitialContinuousState() const override { return options_.a_hat0; }
  void Compute(const ControllerSignals& s, const double* a_hat, double* tau,
               double* a_hat_dot) const override {
    SerialChainSlotineLiLaw<double>(*model_, s.q, s.qd, s.q_d, s.qd_d, s.qdd_d, a_hat,
                                    options_.gains.Kd.data(), options_.gains.Lambda.data(),
                                    options_.gamma_inv.data(), options_.adapt, tau, a_hat_dot);
  }
  void Step(const ControllerSignals& s, const ControlInstant&, const double* a_hat, double*,
            double* tau, double* a_hat_dot, double*) const override {
    Compute(s, a_hat, tau, a_hat_dot);
  }

 private:
  SlotineLiOptions options_;
  std::shared_ptr<const SerialChainControllerModel> model_;
  ControllerSignalList states_;  // a_hat, logged as <name>_hat
};

}  // namespace

SerialChainControllerModel::SerialChainControllerModel(std::shared_ptr<const SerialChain> c,
                                                       BaseParameters b)
    : chain(std::move(c)), base(std::move(b)), parameters(base.parameters) {
  if (base.num_standard != chain->NumParameters())
    throw std::invalid_argument("serial chain controller: base parameters of " +
                                std::to_string(base.num_standard) + " standard columns; expected " +
                                std::to_string(chain->NumParameters()) +
                                " (the rigid body and friction columns of the chain)");
  for (int k : base.independent) friction.push_back(k >= chain->NumInertialParameters());
  const Eigen::MatrixXd& K = base.K;
  k_pinv = K.transpose() *
           (K * K.transpose()).ldlt().solve(Eigen::MatrixXd::Identity(K.rows(), K.rows()));
}

std::vector<double> SerialChainControllerModel::BaseOf(const Eigen::VectorXd& p) const {
  const Eigen::VectorXd beta = base.K * p;
  return std::vector<double>(beta.data(), beta.data() + beta.size());
}

std::vector<double> SerialChainControllerModel::DesignInertia(
    const std::vector<double>& a, const std::vector<double>& q_wp) const {
  const int n = NumAxes();
  if (static_cast<int>(a.size()) != NumParams() || static_cast<int>(q_wp.size()) != n)
    throw std::invalid_argument("serial chain design inertia: " + std::to_string(a.size()) +
                                " parameters and a working point of " +
                                std::to_string(q_wp.size()) + " joints; expected " +
                                std::to_string(NumParams()) + " and " + std::to_string(n));
  const Eigen::VectorXd pi = StandardFromBase(
      base, Eigen::Map<const Eigen::VectorXd>(a.data(), NumParams()), chain->NominalParameters());
  Eigen::MatrixXd M;
  chain->MassMatrix(q_wp.data(), pi.data(), &M);
  return std::vector<double>(M.diagonal().data(), M.diagonal().data() + n);
}

std::unique_ptr<Controller> MakeSerialChainSlotineLi(
    const SlotineLiOptions& options, std::shared_ptr<const SerialChainControllerModel> model,
    const std::string& field) {
  if (!model) throw std::invalid_argument(field + ".model: no serial chain");
  return std::make_unique<SerialChainSlotineLi>(options, std::move(model), field);
}

}  // namespace adaptune
