#include "models/base_parameters.h"

#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <sstream>
#include <stdexcept>

namespace adaptune {

bool BaseParameterOptions::IsValid(std::string* why) const {
  std::ostringstream os;
  if (num_samples < 1) {
    os << "num_samples = " << num_samples << "; expected >= 1";
  } else if (!(rank_tolerance > 0.0 && rank_tolerance < 1.0)) {
    os << "rank_tolerance = " << rank_tolerance << "; expected in (0, 1)";
  } else if (!(zero_tolerance >= 0.0)) {
    os << "zero_tolerance = " << zero_tolerance << "; expected >= 0";
  } else if (!(velocity_scale > 0.0 && std::isfinite(velocity_scale))) {
    os << "velocity_scale = " << velocity_scale << "; expected finite > 0";
  } else if (!(acceleration_scale > 0.0 && std::isfinite(acceleration_scale))) {
    os << "acceleration_scale = " << acceleration_scale << "; expected finite > 0";
  } else {
    return true;
  }
  if (why) *why = os.str();
  return false;
}

Eigen::MatrixXd StackedRandomRegressor(const SerialChain& chain,
                                       const BaseParameterOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument("base parameter options: " + why);
  const int n = chain.NumJoints();
  const int P = options.include_friction ? chain.NumParameters() : chain.NumInertialParameters();
  std::mt19937 rng(options.seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  Eigen::MatrixXd W(static_cast<Eigen::Index>(options.num_samples) * n, P);
  Eigen::VectorXd q(n), qd(n), qdd(n);
  Eigen::MatrixXd Y;
  for (int s = 0; s < options.num_samples; ++s) {
    for (int j = 0; j < n; ++j) {
      const SerialJoint& joint = chain.Description().joints[j];
      const double half = joint.type == JointType::kPrismatic ? 1.0 : std::numbers::pi;
      const double lo = std::isfinite(joint.limits.lower) ? joint.limits.lower : -half;
      const double hi = std::isfinite(joint.limits.upper) ? joint.limits.upper : half;
      q[j] = 0.5 * (lo + hi) + 0.5 * (hi - lo) * unit(rng);
      qd[j] = options.velocity_scale * unit(rng);
      qdd[j] = options.acceleration_scale * unit(rng);
    }
    chain.Regressor(q.data(), qd.data(), qdd.data(), &Y);
    W.middleRows(static_cast<Eigen::Index>(s) * n, n) = Y.leftCols(P);
  }
  return W;
}

BaseParameters ComputeBaseParameters(const SerialChain& chain,
                                     const BaseParameterOptions& options) {
  const Eigen::MatrixXd W = StackedRandomRegressor(chain, options);
  const int P = static_cast<int>(W.cols());
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(W);
  const Eigen::MatrixXd R = qr.matrixR().topRows(std::min<Eigen::Index>(W.rows(), P));
  const auto perm = qr.colsPermutation().indices();

  BaseParameters out;
  out.num_standard = P;
  out.r_diagonal = Eigen::VectorXd::Zero(P);
  for (int k = 0; k < std::min<int>(P, static_cast<int>(R.rows())); ++k)
    out.r_diagonal[k] = std::abs(R(k, k));
  const double r00 = out.r_diagonal[0];
  int r = 0;
  while (r < P && out.r_diagonal[r] > options.rank_tolerance * r00) ++r;
  out.rank = r;
  out.gap = r < P ? (out.r_diagonal[r] > 0.0 ? out.r_diagonal[r - 1] / out.r_diagonal[r]
                                             : std::numeric_limits<double>::infinity())
                  : std::numeric_limits<double>::infinity();
  out.condition_number = r > 0 ? r00 / out.r_diagonal[r - 1] : 0.0;
  for (int k = 0; k < P; ++k) (k < r ? out.independent : out.dependent).push_back(perm[k]);

  // B = R11^-1 R12 (r x (P - r)).
  Eigen::MatrixXd B =
      R.topLeftCorner(r, r).triangularView<Eigen::Upper>().solve(R.block(0, r, r, P - r));
  for (Eigen::Index i = 0; i < B.size(); ++i) {
    if (std::abs(B.data()[i]) <= options.zero_tolerance) B.data()[i] = 0.0;
  }
  out.K = Eigen::MatrixXd::Zero(r, P);
  for (int i = 0; i < r; ++i) {
    out.K(i, out.independent[i]) = 1.0;
    for (int k = 0; k < P - r; ++k) out.K(i, out.dependent[k]) = B(i, k);
  }
  const ParameterList params = chain.Parameters();
  const Eigen::VectorXd nominal = chain.NominalParameters().head(P);
  const Eigen::VectorXd beta0 = out.K * nominal;
  for (int i = 0; i < r; ++i) {
    const ParameterInfo& own = params[out.independent[i]];
    std::ostringstream os;
    os << own.name;
    bool grouped = false;
    for (int k = 0; k < P - r; ++k) {
      const double b = B(i, k);
      if (b == 0.0) continue;
      grouped = true;
      os << (b < 0 ? " - " : " + ");
      if (std::abs(std::abs(b) - 1.0) > 1e-12) os << std::abs(b) << " ";
      os << params[out.dependent[k]].name;
    }
    out.names.push_back(os.str());
    out.parameters.push_back({own.name + (grouped ? "R" : ""), own.unit, beta0[i],
                              -std::numeric_limits<double>::infinity(),
                              std::numeric_limits<double>::infinity(), os.str()});
  }
  return out;
}

Eigen::MatrixXd BaseParameters::BaseRegressor(const Eigen::MatrixXd& Y) const {
  Eigen::MatrixXd Yb(Y.rows(), rank);
  for (int i = 0; i < rank; ++i) Yb.col(i) = Y.col(independent[i]);
  return Yb;
}

Eigen::VectorXd StandardFromBase(const BaseParameters& base, const Eigen::VectorXd& beta,
                                 const Eigen::VectorXd& nominal) {
  if (beta.size() != base.rank || nominal.size() != base.num_standard)
    throw std::invalid_argument("StandardFromBase: " + std::to_string(beta.size()) + " base and " +
                                std::to_string(nominal.size()) + " standard values; expected " +
                                std::to_string(base.rank) + " and " +
                                std::to_string(base.num_standard));
  const Eigen::MatrixXd& K = base.K;
  const Eigen::VectorXd step = (K * K.transpose()).ldlt().solve(beta - K * nominal);
  return nominal + K.transpose() * step;
}

}  // namespace adaptune
