#include "design/design_scenarios.h"

#include <cmath>
#include <filesystem>
#include <limits>
#include <random>
#include <stdexcept>

#include "data/yaml_reader.h"

namespace adaptune {
namespace {

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// A number, or NaN for null or .nan (the report JSON writes non-finite values as null, the
// fitted YAML as .nan).
double NumberOrNull(const Field& f) {
  if (!f.IsDefined() || (f.IsScalar() && Lower(f.Node().Scalar()) == ".nan"))
    return std::numeric_limits<double>::quiet_NaN();
  return f.AsDouble();
}

// Uniform on (0, 1] from the top 53 bits of a 64-bit draw.
double Uniform(std::mt19937_64& rng) {
  return (static_cast<double>(rng() >> 11) + 1.0) * (1.0 / 9007199254740992.0);
}

}  // namespace

int ParameterUncertainty::Index(const std::string& name) const {
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return static_cast<int>(i);
  return -1;
}

ParameterUncertainty LoadParameterUncertainty(const std::string& path) {
  if (!std::filesystem::exists(path))
    throw ConfigError(path + ": no such file (an `adaptune identify` report JSON or fitted YAML)");
  const Field root = LoadYamlFile(path, {});  // JSON is read as YAML flow syntax
  ParameterUncertainty u;
  u.source = path;
  const bool json = Lower(std::filesystem::path(path).extension().string()) == ".json";
  const Field pf = root["parameters"];
  if (json) {
    if (!pf.IsSequence() || pf.Size() == 0)
      pf.Fail("a non-empty list of {name, unit, value, sigma, ...} (an identify report JSON)");
    u.value.resize(static_cast<Eigen::Index>(pf.Size()));
    for (std::size_t i = 0; i < pf.Size(); ++i) {
      const Field e = pf.At(i);
      u.names.push_back(e["name"].AsString());
      u.units.push_back(e.String("unit", ""));
      u.value(static_cast<Eigen::Index>(i)) = e["value"].AsDouble();
    }
    const Field ff = root["free_parameters"];
    const Field cf = root["covariance"];
    if (!ff.IsSequence()) ff.Fail("a list of the free parameters' names");
    const std::vector<std::string> free = ff.AsStrings();
    if (!cf.IsSequence() || cf.Size() != free.size())
      cf.Fail(std::to_string(free.size()) + " rows (one per free parameter)");
    const Eigen::Index n = static_cast<Eigen::Index>(u.names.size());
    u.covariance = Eigen::MatrixXd::Zero(n, n);
    std::vector<int> at;
    for (std::size_t k = 0; k < free.size(); ++k) {
      const int i = u.Index(free[k]);
      if (i < 0) ff.At(k).Fail("a name listed in `parameters`");
      at.push_back(i);
    }
    for (std::size_t r = 0; r < free.size(); ++r) {
      const Field row = cf.At(r);
      if (!row.IsSequence() || row.Size() != free.size())
        row.Fail(std::to_string(free.size()) + " numbers (null for NaN)");
      for (std::size_t c = 0; c < free.size(); ++c)
        u.covariance(at[r], at[c]) = NumberOrNull(row.At(c));
    }
    u.full_covariance = true;
  } else {
    if (!pf.IsMap() || pf.Size() == 0)
      pf.Fail("a map {NAME: {value, sigma, unit}} (an identify fitted-parameter YAML)");
    const std::vector<std::string> keys = pf.Keys();
    const Eigen::Index n = static_cast<Eigen::Index>(keys.size());
    u.value.resize(n);
    u.covariance = Eigen::MatrixXd::Zero(n, n);
    for (Eigen::Index i = 0; i < n; ++i) {
      const Field e = pf[keys[static_cast<std::size_t>(i)]];
      if (!e.IsMap()) e.Fail("{value, sigma, unit}");
      u.names.push_back(keys[static_cast<std::size_t>(i)]);
      u.units.push_back(e.String("unit", ""));
      u.value(i) = e["value"].AsDouble();
      const double sigma = NumberOrNull(e["sigma"]);
      u.covariance(i, i) = e.Bool("fixed", false) ? 0.0 : sigma * sigma;
    }
  }
  for (Eigen::Index i = 0; i < u.value.size(); ++i)
    if (!std::isfinite(u.value(i)))
      throw ConfigError(path + ": parameter " + u.names[static_cast<std::size_t>(i)] +
                        " has no finite value");
  return u;
}

std::vector<Eigen::VectorXd> DrawNormalSamples(const Eigen::VectorXd& mean,
                                               const Eigen::MatrixXd& covariance, int count,
                                               std::uint64_t seed) {
  const Eigen::Index n = mean.size();
  if (n < 1) throw std::invalid_argument("DrawNormalSamples: mean is empty; expected >= 1 entry");
  if (covariance.rows() != n || covariance.cols() != n)
    throw std::invalid_argument("DrawNormalSamples: covariance is " +
                                std::to_string(covariance.rows()) + " x " +
                                std::to_string(covariance.cols()) + "; expected " +
                                std::to_string(n) + " x " + std::to_string(n));
  if (count < 1)
    throw std::invalid_argument("DrawNormalSamples: count = " + std::to_string(count) +
                                "; expected >= 1");
  if (!mean.allFinite() || !covariance.allFinite())
    throw std::invalid_argument("DrawNormalSamples: non-finite mean or covariance entry");
  const double scale = std::max(covariance.cwiseAbs().maxCoeff(), 1e-300);
  if (!((covariance - covariance.transpose()).cwiseAbs().maxCoeff() <= 1e-12 * scale))
    throw std::invalid_argument("DrawNormalSamples: covariance is not symmetric");
  Eigen::MatrixXd L;
  const Eigen::LLT<Eigen::MatrixXd> llt(covariance);
  if (llt.info() == Eigen::Success) {
    L = llt.matrixL();
  } else {
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(covariance);
    const double max_ev = std::max(es.eigenvalues().maxCoeff(), 0.0);
    if (es.eigenvalues().minCoeff() < -1e-12 * std::max(max_ev, scale))
      throw std::invalid_argument("DrawNormalSamples: covariance has a negative eigenvalue (" +
                                  std::to_string(es.eigenvalues().minCoeff()) +
                                  "); expected positive semidefinite");
    L = es.eigenvectors() * es.eigenvalues().cwiseMax(0.0).cwiseSqrt().asDiagonal();
  }
  std::mt19937_64 rng(seed);
  std::vector<Eigen::VectorXd> out;
  out.reserve(static_cast<std::size_t>(count));
  Eigen::VectorXd z(n);
  for (int k = 0; k < count; ++k) {
    for (Eigen::Index i = 0; i < n; i += 2) {
      // Box–Muller: two independent standard normals from two uniforms.
      const double r = std::sqrt(-2.0 * std::log(Uniform(rng)));
      const double phi = 2.0 * M_PI * Uniform(rng);
      z(i) = r * std::cos(phi);
      if (i + 1 < n) z(i + 1) = r * std::sin(phi);
    }
    out.push_back(mean + L * z);
  }
  return out;
}

std::vector<std::vector<int>> CornerSigns(int n, bool all_corners) {
  if (n < 1)
    throw std::invalid_argument("CornerSigns: n = " + std::to_string(n) + "; expected >= 1");
  if (!all_corners) return {std::vector<int>(n, 1), std::vector<int>(n, -1)};
  if (n > 16)
    throw std::invalid_argument("CornerSigns: n = " + std::to_string(n) +
                                " parameters give 2^n corners; expected <= 16");
  std::vector<std::vector<int>> out;
  for (int m = 0; m < (1 << n); ++m) {
    std::vector<int> s(n);
    for (int i = 0; i < n; ++i) s[i] = (m >> (n - 1 - i)) & 1 ? -1 : 1;
    out.push_back(s);
  }
  return out;
}

}  // namespace adaptune
