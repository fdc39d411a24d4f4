// Gain synthesis and verification on the paper's section-4 example.
#include "synthesis/gain_synthesis.h"

#include <gtest/gtest.h>

#include <random>

namespace rt = railcosim::synthesis;
using Mat = Eigen::MatrixXd;

namespace {

const rt::EigenCheck* find_check(const rt::VerifyResult& v, const std::string& prefix) {
  for (const auto& e : v.eigen_checks)
    if (e.name.rfind(prefix, 0) == 0) return &e;
  return nullptr;
}

const rt::ConditionReport* find_condition(const std::vector<rt::ConditionReport>& cs, const std::string& name) {
  for (const auto& c : cs)
    if (c.name.rfind(name, 0) == 0) return &c;
  return nullptr;
}

double max_real_eig(const Mat& m) {
  Eigen::EigenSolver<Mat> es(m, false);
  return es.eigenvalues().real().maxCoeff();
}

// One synthesis per test process (each test runs in its own process under ctest).
const rt::SynthesisResult& synthesized() {
  static const rt::SynthesisResult r = rt::synthesize(rt::paper_example());
  return r;
}

}  // namespace

TEST(GainSynthesis, LaplacianEigenvaluesAreTheComputedOnesNotThePrintedLambdaMax) {
  const Eigen::VectorXd lam = rt::laplacian_eigenvalues(rt::paper_example());
  ASSERT_EQ(lam.size(), 3);
  EXPECT_NEAR(lam(0), 0.19806, 1e-5);
  EXPECT_NEAR(lam(1), 1.55496, 1e-5);
  EXPECT_NEAR(lam(2), 3.24698, 1e-5);  // the paper prints 3.2407
}

TEST(GainSynthesis, Theorem2ReportsInfeasibleOnPaperExampleWithStructuralReason) {
  const auto p = rt::paper_example();
  const auto r = rt::theorem2(p);
  EXPECT_FALSE(r.feasible);
  EXPECT_TRUE(r.structural_obstruction);
  const double lmax = 3.246979603717467;
  EXPECT_NEAR(r.gamma2_11_lower_bound, p.X2 * p.rho_M * lmax * lmax, 1e-9);
  // The margin cannot exceed −Γ̆₂(1,1) < −X₂ϱ_Mλmax²: far from feasible.
  EXPECT_LT(r.margin, -60.0);
  EXPECT_GT(r.gamma2_11_at_solution, r.gamma2_11_lower_bound * (1.0 - 1e-6));  // p11 >= 0 up to solver accuracy
  EXPECT_NE(r.reason.find("(1,1)"), std::string::npos) << r.reason;
  EXPECT_NE(r.reason.find("first column of A"), std::string::npos) << r.reason;
  EXPECT_FALSE(r.to_text().empty());
}

TEST(GainSynthesis, Theorem2Gamma2EntryIsPositiveForEveryP2AndZ) {
  // Direct numerical confirmation of the algebra, independent of the solver.
  const auto p = rt::paper_example();
  const double lmax = rt::laplacian_eigenvalues(p).maxCoeff();
  std::mt19937 gen(7);
  std::normal_distribution<double> nd(0.0, 100.0);
  for (int trial = 0; trial < 200; ++trial) {
    Mat R(2, 2);
    R << nd(gen), nd(gen), nd(gen), nd(gen);
    const Mat P2 = R * R.transpose() + 1e-9 * Mat::Identity(2, 2);
    Mat Z(1, 2);
    Z << nd(gen), nd(gen);
    const Mat BZ = p.B * Z;
    const Mat g2 = p.A.transpose() * P2 + P2 * p.A - BZ - BZ.transpose() +
                   p.X2 * p.rho_M * lmax * lmax * p.C.transpose() * p.C + p.epsilon * P2;
    EXPECT_NEAR(g2(0, 0), p.X2 * p.rho_M * lmax * lmax + p.epsilon * P2(0, 0), 1e-9 * (1 + P2(0, 0)));
    EXPECT_GT(g2(0, 0), 0.0);
  }
}

TEST(GainSynthesis, VerifyRejectsPaperPrintedGains) {
  const auto v = rt::verify(rt::paper_example(), rt::paper_printed_L(), rt::paper_printed_K());
  EXPECT_FALSE(v.gains_accepted);
  const auto* abk = find_check(v, "A - BK");
  ASSERT_NE(abk, nullptr);
  EXPECT_FALSE(abk->hurwitz);
  for (const auto& e : v.eigen_checks) {
    if (e.name.rfind("A - lambda*L*C", 0) == 0) {
      EXPECT_FALSE(e.hurwitz) << e.name;
    }
  }
  const auto* joint = find_condition(v.gain_conditions, "(29)+(30)");
  ASSERT_NE(joint, nullptr);
  EXPECT_FALSE(joint->holds);
  EXPECT_NE(v.summary.find("REJECTED"), std::string::npos);
}

// Issue 14: a cut-off train keeps applying u = −K x̂ to its observer, so the check is
// A − BK − l̄_ii LC. With the paper's K sign-flipped and a fast L, A − l̄_33 LC is stable but the
// right matrix has an eigenvalue at +3.85 (the run diverges at 33.1 s); verify must say so.
TEST(GainSynthesis, TheCutOffObserverCheckIncludesTheControlInput) {
  Mat L(2, 1), K(1, 2);
  L << 41.09, 3.150;
  K << 864.8314, 767.2462;
  const rt::GainProblem p = rt::paper_example();
  const auto v = rt::verify(p, L, K);
  const auto* train3 = find_check(v, "attacked train 3");
  ASSERT_NE(train3, nullptr);
  EXPECT_NE(train3->name.find("A - BK - lbar_ii*L*C"), std::string::npos) << train3->name;
  EXPECT_FALSE(train3->hurwitz);
  EXPECT_NEAR(train3->max_real, 3.854, 0.005);
  EXPECT_NEAR(train3->max_real, max_real_eig(p.A - p.B * K - p.laplacian(2, 2) * L * p.C), 1e-9);
  EXPECT_LT(max_real_eig(p.A - p.laplacian(2, 2) * L * p.C), 0.0);  // what the old check looked at
  EXPECT_FALSE(v.gains_accepted);
}

TEST(GainSynthesis, VerifyRejectsPrintedGainsUnderEitherSign) {
  const auto p = rt::paper_example();
  // Flipping K's sign stabilises A − BK (with |K| in the hundreds), but the observer stays unstable
  // whichever sign L is given: for C = [1 1] it needs l1 + l2 > 0 and l2 > 0.
  for (const double sl : {1.0, -1.0}) {
    const auto v = rt::verify(p, sl * rt::paper_printed_L(), -rt::paper_printed_K());
    EXPECT_FALSE(v.gains_accepted);
    EXPECT_TRUE(find_check(v, "A - BK")->hurwitz);
    EXPECT_FALSE(find_check(v, "A - lambda*L*C")->hurwitz);
  }
}

TEST(GainSynthesis, VerifyReportsDataConditionsOfTheorem1) {
  const auto v = rt::verify(rt::paper_example(), rt::paper_printed_L(), rt::paper_printed_K());
  const auto* c27 = find_condition(v.data_conditions, "(27)");
  const auto* c28 = find_condition(v.data_conditions, "(28)");
  const auto* c31 = find_condition(v.data_conditions, "(31)");
  ASSERT_TRUE(c27 && c28 && c31);
  EXPECT_TRUE(c27->holds);   // G = diag(3, 5, 6)
  EXPECT_FALSE(c28->holds);  // ED is not symmetric: sym(mu) is indefinite
  EXPECT_TRUE(c31->holds);
  EXPECT_NEAR(c31->margin, (0.25 - 0.005) / ((0.25 + 5.0) * 0.04), 1e-12);
}

TEST(GainSynthesis, SynthesisIsFeasibleAndVerifyAcceptsTheSynthesizedGains) {
  const auto& s = synthesized();
  ASSERT_TRUE(s.feasible) << s.message;
  const auto v = rt::verify(s.certified, s.L, s.K);
  EXPECT_TRUE(v.gains_accepted) << v.to_text();
  const auto* joint = find_condition(v.gain_conditions, "(29)+(30)");
  ASSERT_NE(joint, nullptr);
  EXPECT_GT(joint->margin, 0.0);
  const auto* c29 = find_condition(v.gain_conditions, "(29) per mode");
  ASSERT_NE(c29, nullptr);
  EXPECT_TRUE(c29->holds);
  // The certificate really is one: re-check P1, P2 positive definite.
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<Mat>(v.P1).eigenvalues().minCoeff(), 0.0);
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<Mat>(v.P2).eigenvalues().minCoeff(), 0.0);
  EXPECT_FALSE(s.to_text().empty());
}

TEST(GainSynthesis, SynthesizedClosedLoopIsHurwitz) {
  const auto& s = synthesized();
  ASSERT_TRUE(s.feasible) << s.message;
  const auto p = rt::paper_example();
  EXPECT_LT(max_real_eig(p.A - p.B * s.K), 0.0);
  for (const double lam : {0.19806, 1.55496, 3.24698}) EXPECT_LT(max_real_eig(p.A - lam * s.L * p.C), 0.0);
  for (int i = 0; i < 3; ++i) EXPECT_LT(max_real_eig(p.A - p.laplacian(i, i) * s.L * p.C), 0.0);
  // Stacked closed loop (ξ, e_x): ξ' = (I⊗(A−BK))ξ + (I⊗BK)e_x, e_x' = (I⊗A − L̄⊗LC)e_x.
  const Mat I3 = Mat::Identity(3, 3);
  auto kron = [](const Mat& a, const Mat& b) {
    Mat r(a.rows() * b.rows(), a.cols() * b.cols());
    for (int i = 0; i < a.rows(); ++i)
      for (int j = 0; j < a.cols(); ++j) r.block(i * b.rows(), j * b.cols(), b.rows(), b.cols()) = a(i, j) * b;
    return r;
  };
  Mat big = Mat::Zero(12, 12);
  big.topLeftCorner(6, 6) = kron(I3, p.A - p.B * s.K);
  big.topRightCorner(6, 6) = kron(I3, p.B * s.K);
  big.bottomRightCorner(6, 6) = kron(I3, p.A) - kron(p.laplacian, s.L * p.C);
  EXPECT_LT(max_real_eig(big), 0.0);
}

TEST(GainSynthesis, TheSearchWithoutAnAccelerationBoundKeepsThePolesOfABKWithinPoleMax) {
  const auto& s = synthesized();
  ASSERT_TRUE(s.feasible) << s.message;
  const rt::SynthesisOptions o;
  EXPECT_FALSE(o.accel_max.has_value());  // no hidden cap: only the documented pole bound
  const auto p = rt::paper_example();
  const Eigen::VectorXcd ev = Eigen::EigenSolver<Mat>(p.A - p.B * s.K, false).eigenvalues();
  EXPECT_LE(ev.cwiseAbs().maxCoeff(), o.pole_max * (1 + 1e-9));
  EXPECT_GT(s.K(0, 0), 0.0);
  EXPECT_GT(s.K(0, 1), 0.0);
  EXPECT_LE(s.L.norm(), o.observer_gain_max * (1 + 1e-9));
  EXPECT_TRUE(s.K.allFinite() && s.L.allFinite());
}

TEST(GainSynthesis, AnAccelerationBoundWhenGivenIsRespected) {
  rt::SynthesisOptions o;
  o.accel_max = 2.0;  // m/s² for |Δs| <= 20 m, |Δv| <= 5 m/s
  const auto s = rt::synthesize(rt::paper_example(), o);
  ASSERT_TRUE(s.feasible) << s.message;
  EXPECT_LE(std::abs(s.K(0, 0)) * o.position_ref + std::abs(s.K(0, 1)) * o.velocity_ref, *o.accel_max * (1 + 1e-9));
  EXPECT_NEAR(s.peak_accel_bound, std::abs(s.K(0, 0)) * o.position_ref + std::abs(s.K(0, 1)) * o.velocity_ref, 1e-12);
  EXPECT_TRUE(rt::verify(s.certified, s.L, s.K).gains_accepted);
  // A tighter bound cannot certify more than the unbounded search.
  EXPECT_LT(s.best_rho_M, synthesized().best_rho_M);
}

TEST(GainSynthesis, TheSearchCertifiesFarMoreThanTheOldCappedSynthesis) {
  const auto& s = synthesized();
  ASSERT_TRUE(s.feasible) << s.message;
  // The synthesis before the search (7x7 grid under |k1|·20 + |k2|·5 <= 1 m/s²) certified at most
  // ϱ_M = 1.877e-4 with its gains (docs/model.md §3.5.2 before issue 14).
  const double old_max_certified = 1.877e-4;
  EXPECT_GT(s.max_certified_rho_M, 20.0 * old_max_certified);
  EXPECT_GT(s.certified.rho_M, 10.0 * old_max_certified);
  EXPECT_GE(s.best_rho_M, 0.5 * s.max_certified_rho_M);  // the chosen L comes from the best K
  EXPECT_LE(s.certified.rho_M, s.max_certified_rho_M);
  EXPECT_GT(s.certificate.max_epsilon, s.certified.epsilon);  // ε certified with slack
}

TEST(GainSynthesis, TheSmallestLambdaForCondition30IsMinimal) {
  const auto& s = synthesized();
  ASSERT_TRUE(s.feasible) << s.message;
  const double lambda_min = s.certificate.Lambda_min;
  ASSERT_GT(lambda_min, 0.0);
  rt::GainProblem q = s.certified;
  q.Lambda = lambda_min;
  EXPECT_TRUE(rt::joint_certificate_exists(q, s.L, s.K));
  q.Lambda = 0.99 * lambda_min;
  EXPECT_FALSE(rt::joint_certificate_exists(q, s.L, s.K));
  EXPECT_DOUBLE_EQ(s.certified.Lambda, lambda_min);  // the certificate verify accepts uses it
}

TEST(GainSynthesis, TheAttackBoundIsFormula31WithTheSmallestLambda) {
  const auto& s = synthesized();
  ASSERT_TRUE(s.feasible) << s.message;
  const rt::GainProblem& c = s.certified;
  const double rate = (c.epsilon - c.sigma) / ((c.epsilon + s.certificate.Lambda_min) * c.vartheta);
  EXPECT_NEAR(s.certificate.attack.retries_per_s, rate, 1e-12 * rate);
  EXPECT_NEAR(s.certificate.attack.time_share, rate * c.vartheta, 1e-12);
  const rt::AttackBound paper = rt::attack_rate_bound(0.25, 0.005, 5.0, 0.04);
  EXPECT_NEAR(paper.retries_per_s, 0.245 / (5.25 * 0.04), 1e-12);
  EXPECT_NEAR(paper.time_share, 0.245 / 5.25, 1e-12);  // 4.67 % (docs/model.md §3.6, 10.)
}

TEST(GainSynthesis, CertifyFindsTheLargestRhoOfGivenGainsBelowThePapersValue) {
  const auto& s = synthesized();
  ASSERT_TRUE(s.feasible) << s.message;
  // The paper's ϱ_M = 0.3 is beyond every K: certify falls back to half the largest.
  const rt::Certificate c = rt::certify(rt::paper_example(), s.L, s.K);
  EXPECT_GT(c.max_rho_M, 0.0);
  EXPECT_LT(c.max_rho_M, 0.3);
  EXPECT_DOUBLE_EQ(c.rho_M, 0.5 * c.max_rho_M);
  EXPECT_TRUE(c.certified) << c.message;
  EXPECT_TRUE(rt::verify(c.scalars, s.L, s.K).gains_accepted);
}

TEST(GainSynthesis, SynthesisReportsMaxCertifiedRhoBelowThePapersValue) {
  const auto& s = synthesized();
  ASSERT_TRUE(s.feasible) << s.message;
  EXPECT_GT(s.max_certified_rho_M, 0.0);
  EXPECT_GE(s.max_certified_rho_M, s.certified.rho_M);
  EXPECT_LT(s.max_certified_rho_M, s.paper_rho_M);
  EXPECT_LT(s.best_rho_M, s.paper_rho_M);
  // The paper's printed scalars cannot certify these gains either.
  EXPECT_FALSE(rt::verify(rt::paper_example(), s.L, s.K).gains_accepted);
}
