#include "identify/oe_emps.h"

namespace adaptune {

OutputErrorProblem MakeEmpsOutputErrorProblem(const LoggedRun& run,
                                              const EmpsOutputErrorOptions& options) {
  const Channel& qm = run.Get("qm");
  const Channel& qg = run.Get("qg");
  const Channel& vir = run.Get("vir");
  OutputErrorProblem pr;
  pr.plant_model = "emps";
  FrictionSpec fr;
  if (options.asymmetric) {
    fr.kind = FrictionKind::kAsymmetric;
    fr.Fc = fr.Fc_neg = options.Fc;
    fr.Fv = fr.Fv_neg = options.Fv;
    fr.names = {"Fcp", "Fvp", "Fcn", "Fvn"};
  } else {
    fr.kind = FrictionKind::kCoulombViscous;
    fr.Fc = options.Fc;
    fr.Fv = options.Fv;
    fr.names = {"Fc", "Fv"};
  }
  pr.plant_options.friction = {fr};
  pr.plant_options.actuators = {ActuatorSpec{}};
  pr.parameter_values = {{"M", options.M}, {"offset", options.asymmetric ? 0.0 : options.offset}};
  if (options.asymmetric) {
    // As the benchmark's asymmetric model: no offset (it is nearly collinear with Fc+ - Fc-).
    pr.estimate = {{"M"}, {"Fvp"}, {"Fcp"}, {"Fvn"}, {"Fcn"}};
  } else {
    pr.estimate = {{"M"}, {"Fv"}, {"Fc"}, {"offset"}};
  }
  pr.outputs = {"q"};
  pr.excitation = OeExcitation::kEmpsCascade;
  auto scalar = [&](const char* name, double fallback) {
    const auto it = run.scalars.find(name);
    return it == run.scalars.end() ? fallback : it->second;
  };
  pr.cascade.kp = scalar("kp", pr.cascade.kp);
  pr.cascade.kv = scalar("kv", pr.cascade.kv);
  pr.cascade.gtau = scalar("gtau", pr.cascade.gtau);
  pr.cascade.sample_period_s = options.sample_period_s;
  OutputErrorRun r;
  r.name = run.source.empty() ? "emps" : run.source;
  r.sample_period_s = options.sample_period_s;
  r.reference = {qg.values};
  r.measured = {qm.values};
  std::vector<double> force(vir.values.size());
  for (std::size_t k = 0; k < force.size(); ++k) force[k] = pr.cascade.gtau * vir.values[k];
  r.command = {std::move(force)};
  r.initial_state = {qm.values.empty() ? 0.0 : qm.values[0], 0.0};
  pr.runs.push_back(std::move(r));
  return pr;
}

}  // namespace adaptune
