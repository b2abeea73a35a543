#include "cli/observer.h"

#include <cmath>
#include <complex>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <vector>

#include "cli/app.h"
#include "data/logged_run.h"
#include "data/yaml_reader.h"
#include "design/observer.h"

namespace adaptune::cli {
namespace {

struct AxisResult {
  std::string name;
  double mass_kg = 0.0;
  double Q = 0.0;
  double R = 0.0;
  std::string noise_source;  // "config" or the run file
  KalmanDesign design;
  std::vector<std::complex<double>> poles;
};

std::string G10(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

nlohmann::json Finite(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

nlohmann::json MatrixJson(const Eigen::MatrixXd& m) {
  nlohmann::json j = nlohmann::json::array();
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    nlohmann::json row = nlohmann::json::array();
    for (Eigen::Index c = 0; c < m.cols(); ++c) row.push_back(Finite(m(r, c)));
    j.push_back(row);
  }
  return j;
}

std::string MatrixText(const Eigen::MatrixXd& m) {
  std::string s = "[";
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    if (r) s += "; ";
    for (Eigen::Index c = 0; c < m.cols(); ++c) s += (c ? ", " : "") + G10(m(r, c));
  }
  return s + "]";
}

std::complex<double> Rate(std::complex<double> z, double Ts) { return std::log(z) / Ts; }

std::string ComplexText(std::complex<double> z) {
  if (z.imag() == 0.0) return G10(z.real());
  return G10(z.real()) + (z.imag() < 0 ? " - " : " + ") + G10(std::abs(z.imag())) + "j";
}

double PositiveDouble(const Field& f) {
  const double v = f.AsDouble();
  if (!std::isfinite(v) || v <= 0.0) f.Fail("a number > 0");
  return v;
}

AxisResult ReadAxis(const Field& a, double Ts, const std::filesystem::path& base) {
  a.CheckKeys({"name", "mass_kg", "Q", "R", "run", "position", "force", "time", "coulomb_N",
               "encoder_resolution", "position_scale", "force_scale", "q_method"});
  AxisResult r;
  r.name = a["name"].AsString();
  if (r.name.empty()) a["name"].Fail("a non-empty name");
  r.mass_kg = PositiveDouble(a["mass_kg"]);
  const bool from_run = a["run"].IsDefined();
  if (!from_run) {
    for (const char* k : {"position", "force", "time", "coulomb_N", "encoder_resolution",
                          "position_scale", "force_scale", "q_method"})
      if (a[k].IsDefined()) a[k].FailMessage("only allowed together with `run`");
    const Field q = a["Q"];
    r.Q = q.AsDouble();
    if (!std::isfinite(r.Q) || r.Q < 0.0) q.Fail("a number >= 0");
    r.R = PositiveDouble(a["R"]);
    r.noise_source = "config";
    return r;
  }
  for (const char* k : {"Q", "R"})
    if (a[k].IsDefined())
      a[k].FailMessage("give either Q and R, or run/position/force/coulomb_N/encoder_resolution");
  std::filesystem::path run_path = a["run"].AsString();
  if (run_path.is_relative()) run_path = base / run_path;
  const std::string position = a["position"].AsString();
  const std::string force = a["force"].AsString();
  const std::string time = a.String("time", "t");
  const double coulomb = a["coulomb_N"].AsDouble();
  if (!std::isfinite(coulomb) || coulomb < 0.0) a["coulomb_N"].Fail("a number >= 0");
  const double resolution = PositiveDouble(a["encoder_resolution"]);
  const double pos_scale =
      a["position_scale"].IsDefined() ? PositiveDouble(a["position_scale"]) : 1.0;
  const double force_scale = a["force_scale"].IsDefined() ? PositiveDouble(a["force_scale"]) : 1.0;
  const std::string q_method = a.String("q_method", "zoh");
  if (q_method != "zoh" && q_method != "thesis") a["q_method"].Fail("zoh or thesis");

  LoggedRun run;
  try {
    run = ReadLoggedRun(run_path.string());
  } catch (const std::runtime_error& e) {
    throw std::invalid_argument(a["run"].Where() + ": " + e.what());
  }
  try {
    if (run.Find(time)) {
      run.Validate(time);
      const auto& t = run.Get(time).values;
      if (t.size() >= 2) {
        const double dt = (t.back() - t.front()) / static_cast<double>(t.size() - 1);
        if (std::abs(dt - Ts) > 0.01 * Ts)
          a["run"].FailMessage("mean sample spacing of channel `" + time + "` is " + G10(dt) +
                               " s, but sample_period_s = " + G10(Ts));
      }
    }
    std::vector<double> x = run.Get(position).values;
    std::vector<double> f = run.Get(force).values;
    for (double& v : x) v *= pos_scale;
    for (double& v : f) v *= force_scale;
    const ProcessNoiseEstimate est =
        EstimateProcessNoise(x, f, r.mass_kg, coulomb * force_scale, Ts);
    r.Q = q_method == "zoh" ? est.Q : est.residual_variance;
  } catch (const ConfigError&) {
    throw;
  } catch (const std::invalid_argument& e) {
    throw ConfigError(a["run"].Where() + ": " + e.what());
  }
  r.R = MeasurementNoiseFromResolution(resolution * pos_scale);
  r.noise_source = run_path.string();
  return r;
}

}  // namespace

void SetupObserver(CLI::App& app, ObserverOptions& o) {
  app.add_option("config", o.config, "observer config (YAML): sample_period_s and axes")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_flag("--json", o.json, "print JSON (keys in docs/observer.md)");
  app.footer(
      "Example (thesis App. E, x and y axes of the actual XY-table, mm/mN units):\n"
      "  adaptune observer data/examples/observer_app_e.yaml\n"
      "Exit codes: 0 ok, 1 Riccati equation did not converge, 2 bad input.");
}

int RunObserver(const ObserverOptions& o, std::ostream& out, std::ostream& err) {
  const Field root = LoadYamlFile(o.config, {});
  root.CheckKeys({"description", "sample_period_s", "axes"});
  const double Ts = PositiveDouble(root["sample_period_s"]);
  const Field axes = root["axes"];
  if (!axes.IsSequence() || axes.Size() == 0) axes.Fail("a non-empty list of axes");
  const std::filesystem::path base = std::filesystem::path(o.config).parent_path();
  std::vector<AxisResult> results;
  for (std::size_t i = 0; i < axes.Size(); ++i) {
    AxisResult r = ReadAxis(axes.At(i), Ts, base);
    const AxisModel m = AxisObserverModel(r.mass_kg, Ts);
    r.design = DesignSteadyStateKalman(m.A, m.G, m.C, Eigen::MatrixXd::Constant(1, 1, r.Q),
                                       Eigen::MatrixXd::Constant(1, 1, r.R));
    r.poles = ObserverPoles(m.A, m.C, r.design.K);
    results.push_back(std::move(r));
  }
  bool all_converged = true;
  for (const auto& r : results) all_converged = all_converged && r.design.converged;

  if (o.json) {
    nlohmann::json j;
    j["config"] = o.config;
    j["sample_period_s"] = Ts;
    j["axes"] = nlohmann::json::array();
    for (const auto& r : results) {
      nlohmann::json a = {{"name", r.name},
                          {"mass_kg", r.mass_kg},
                          {"Q", r.Q},
                          {"R", r.R},
                          {"noise_source", r.noise_source},
                          {"L", MatrixJson(r.design.L)},
                          {"K", MatrixJson(r.design.K)},
                          {"M", MatrixJson(r.design.M)},
                          {"P", MatrixJson(r.design.P)},
                          {"iterations", r.design.iterations},
                          {"residual", Finite(r.design.residual)},
                          {"converged", r.design.converged},
                          {"stabilizing", r.design.stabilizing}};
      a["poles"] = nlohmann::json::array();
      for (const auto& p : r.poles) {
        const auto s = Rate(p, Ts);
        a["poles"].push_back({{"re", p.real()},
                              {"im", p.imag()},
                              {"abs", std::abs(p)},
                              {"rate_re", Finite(s.real())},
                              {"rate_im", Finite(s.imag())}});
      }
      j["axes"].push_back(a);
    }
    j["converged"] = all_converged;
    out << j.dump(2) << "\n";
  } else {
    out << o.config << ": steady-state Kalman one-step-ahead observer, Ts = " << G10(Ts) << " s\n";
    for (const auto& r : results) {
      out << "axis " << r.name << ": P_m = " << G10(r.mass_kg) << ", Q = " << G10(r.Q)
          << ", R = " << G10(r.R) << " (" << r.noise_source << ")\n"
          << "  L = " << MatrixText(r.design.L) << "\n"
          << "  K = A L = " << MatrixText(r.design.K) << "\n"
          << "  M (a priori) = " << MatrixText(r.design.M) << "\n"
          << "  P (a posteriori) = " << MatrixText(r.design.P) << "\n"
          << "  " << (r.design.converged ? "converged" : "NOT converged") << " after "
          << r.design.iterations << " iterations (residual " << G10(r.design.residual) << ")\n"
          << "  observer poles (eig(A - K C)):\n";
      for (const auto& p : r.poles) {
        const auto s = Rate(p, Ts);
        out << "    z = " << ComplexText(p) << "  |z| = " << G10(std::abs(p))
            << "  ln(z)/Ts = " << ComplexText(s) << " rad/s\n";
      }
    }
  }
  if (!all_converged) {
    err << "error: the Riccati equation did not converge for axis";
    for (const auto& r : results)
      if (!r.design.converged) err << " " << r.name;
    err << "\n";
    return kExitFailure;
  }
  return kExitOk;
}

}  // namespace adaptune::cli
