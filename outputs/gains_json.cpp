#include "outputs/gains_json.h"

#include <cmath>

#include "scenarios/simulation.h"
#include "synthesis/gain_synthesis.h"

namespace railcosim::outputs {
namespace {

using Json = nlohmann::ordered_json;

Json number(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }

Json vector_of(const Eigen::MatrixXd& m) {
  Json out = Json::array();
  for (Eigen::Index i = 0; i < m.size(); ++i) out.push_back(number(m.data()[i]));
  return out;
}

Json checks_of(const synthesis::VerifyResult& v) {
  Json checks = Json::array();
  for (const auto& [kind, list] : {std::pair{"data", &v.data_conditions}, std::pair{"gain", &v.gain_conditions}}) {
    for (const synthesis::ConditionReport& c : *list) {
      checks.push_back({{"kind", kind}, {"name", c.name}, {"holds", c.holds}, {"value", number(c.margin)},
                        {"detail", c.detail}});
    }
  }
  for (const synthesis::EigenCheck& e : v.eigen_checks) {
    Json eig = Json::array();
    for (const std::complex<double>& z : e.eigenvalues) eig.push_back({number(z.real()), number(z.imag())});
    // value: the largest real part (Hurwitz: < 0); an informational check (required false) holds.
    checks.push_back({{"kind", "eigenvalues"}, {"name", e.name}, {"holds", e.hurwitz || !e.required},
                      {"value", number(e.max_real)}, {"required", e.required}, {"eigenvalues", eig}});
  }
  return checks;
}

// The (29)/(30)/(31) trade-off of fixed gains (synthesis::certify).
Json certificate_of(const synthesis::Certificate& c) {
  const bool has_lambda = c.Lambda_min > 0.0;
  return {{"certified", c.certified},
          {"rho_M", number(c.rho_M)},
          {"max_rho_M", number(c.max_rho_M)},
          {"epsilon", number(c.scalars.epsilon)},
          {"max_epsilon", number(c.max_epsilon)},
          {"Lambda_min", has_lambda ? number(c.Lambda_min) : Json(nullptr)},
          {"attack_retries_per_s", has_lambda ? number(c.attack.retries_per_s) : Json(nullptr)},
          {"attack_time_share", has_lambda ? number(c.attack.time_share) : Json(nullptr)},
          {"scalars", has_lambda ? Json{{"X1", number(c.scalars.X1)}, {"X2", number(c.scalars.X2)},
                                        {"H1", number(c.scalars.H1)}, {"H2", number(c.scalars.H2)},
                                        {"rho1", number(c.scalars.rho1)}, {"rho2", number(c.scalars.rho2)},
                                        {"sigma", number(c.scalars.sigma)}, {"vartheta", number(c.scalars.vartheta)}}
                                 : Json(nullptr)},
          {"message", c.message}};
}

Json synthesis_of(const synthesis::SynthesisResult& r) {
  const synthesis::SynthesisOptions& o = r.options;
  return {{"feasible", r.feasible},
          {"L", r.feasible ? vector_of(r.L) : Json(nullptr)},
          {"K", r.feasible ? vector_of(r.K) : Json(nullptr)},
          {"certified_rho_M", r.feasible ? number(r.certified.rho_M) : Json(nullptr)},
          {"max_certified_rho_M", number(r.max_certified_rho_M)},
          {"best_rho_M", number(r.best_rho_M)},
          {"paper_rho_M", number(r.paper_rho_M)},
          {"peak_accel_bound_mps2", number(r.peak_accel_bound)},
          {"bounds", {{"accel_max_mps2", o.accel_max ? number(*o.accel_max) : Json(nullptr)},
                      {"position_ref_m", number(o.position_ref)},
                      {"velocity_ref_mps", number(o.velocity_ref)},
                      {"pole_max_per_s", number(o.pole_max)},
                      {"observer_gain_max", number(o.observer_gain_max)}}},
          {"certificate", r.K.size() > 0 ? certificate_of(r.certificate) : Json(nullptr)},
          {"message", r.message}};
}

}  // namespace

Json gains_json(const scenarios::Scenario& s, bool& feasible) {
  const synthesis::GainProblem problem = scenarios::make_gain_problem(s);
  const synthesis::Theorem2Result t2 = synthesis::theorem2(problem);
  Json out;
  out["scenario"] = s.file;
  out["theorem2"] = {{"feasible", t2.feasible},
                     {"margin", number(t2.margin)},
                     {"status", synthesis::to_string(t2.status)},
                     {"structural_obstruction", t2.structural_obstruction},
                     {"reason", t2.reason}};
  Eigen::MatrixXd L(2, 1), K(1, 2);
  L << s.gains.l[0], s.gains.l[1];
  K << s.gains.k[0], s.gains.k[1];
  feasible = true;
  out["synthesis"] = nullptr;
  // The design search runs for every scenario (what `gains: synthesize` would choose).
  const synthesis::SynthesisOptions options = scenarios::make_synthesis_options(s);
  const synthesis::SynthesisResult r = synthesis::synthesize(problem, options);
  out["design"] = synthesis_of(r);
  if (s.gains.synthesize) {
    out["synthesis"] = out["design"];
    feasible = r.feasible;
    if (r.feasible) L = r.L, K = r.K;
  }
  if (!feasible) {
    // No gains: the run would fail (exit 1) rather than use the scenario's defaults.
    out["gains"] = nullptr;
    out["certificate"] = nullptr;
    out["verify"] = nullptr;
    return out;
  }
  out["gains"] = {{"L", vector_of(L)}, {"K", vector_of(K)}, {"synthesized", s.gains.synthesize}};
  // Synthesized gains: the search's own certificate (it may have lowered ε to find them);
  // certifying them again at the problem's ε would contradict it.
  out["certificate"] = certificate_of(s.gains.synthesize ? r.certificate : synthesis::certify(problem, L, K, options));
  const synthesis::VerifyResult v = synthesis::verify(problem, L, K);
  out["verify"] = {{"gains_accepted", v.gains_accepted},
                   {"data_conditions_hold", v.data_conditions_hold},
                   {"summary", v.summary},
                   {"checks", checks_of(v)}};
  return out;
}

}  // namespace railcosim::outputs
