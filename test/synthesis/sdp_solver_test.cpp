// CSDP wrapper: analytic optima, rejection of malformed input (instead of CSDP's exit()),
// silence on stdout, independence of ./param.csdp, and thread safety.
#include "synthesis/csdp_solver.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <thread>
#include <unistd.h>
#include <vector>

namespace rt = railcosim::synthesis;
using Mat = Eigen::MatrixXd;

namespace {

Mat m2(double a, double b, double c, double d) {
  Mat m(2, 2);
  m << a, b, c, d;
  return m;
}

// max tr(C X) s.t. tr(X) = 1, X ⪰ 0  ->  λmax(C) = 3 for C = [2 1; 1 2].
rt::SdpProblem max_eigenvalue_primal() {
  rt::SdpProblem p;
  p.blocks = {{rt::SdpBlockKind::Dense, 2}};
  p.c = {m2(2, 1, 1, 2)};
  p.constraints = {{{{0, Mat::Identity(2, 2)}}, 1.0}};
  return p;
}

// min x  s.t.  [x 1; 1 y] ⪰ 0,  y ≤ 4   ->  x* = 1/4.
rt::LmiProblem bounded_lmi() {
  rt::LmiProblem p;
  const int x = p.add_scalar("x");
  const int y = p.add_scalar("y");
  rt::AffineMatrix m(2, 2);
  m.add_term(x, m2(1, 0, 0, 0));
  m.add_term(y, m2(0, 0, 0, 1));
  m += rt::AffineMatrix(m2(0, 1, 1, 0));
  p.add_lmi_nsd(-m, "[x 1; 1 y] >= 0");
  p.add_bounds(y, -INFINITY, 4.0);
  p.set_cost(x, 1.0);
  return p;
}

}  // namespace

TEST(SdpSolver, SolvesPrimalFormSdpToAnalyticOptimum) {
  const auto sol = rt::solve_sdp(max_eigenvalue_primal());
  ASSERT_EQ(sol.status, rt::SdpStatus::Optimal) << sol.message;
  EXPECT_NEAR(sol.primal_objective, 3.0, 1e-6);
  EXPECT_NEAR(sol.dual_objective, 3.0, 1e-6);
  // X* = v vᵀ with v = [1 1]/√2.
  EXPECT_NEAR(sol.x[0](0, 1), 0.5, 1e-5);
  EXPECT_NEAR(sol.x[0](0, 0), 0.5, 1e-5);
  // Z = y·I − C ⪰ 0 with y = 3.
  EXPECT_NEAR(sol.y(0), 3.0, 1e-6);
}

TEST(SdpSolver, SolvesLmiMaxEigenvalueToAnalyticOptimum) {
  rt::LmiProblem p;
  const int t = p.add_scalar("t");
  rt::AffineMatrix m(m2(2, 1, 1, 2));
  m.add_term(t, -Mat::Identity(2, 2));
  p.add_lmi_nsd(m, "M - tI <= 0");
  p.set_cost(t, 1.0);
  const auto sol = rt::solve_lmi(p);
  ASSERT_TRUE(sol.solved()) << sol.message;
  EXPECT_NEAR(sol.y(t), 3.0, 1e-6);
}

TEST(SdpSolver, SolvesBoundedLmiToAnalyticOptimum) {
  const auto sol = rt::solve_lmi(bounded_lmi());
  ASSERT_TRUE(sol.solved()) << sol.message;
  EXPECT_NEAR(sol.y(0), 0.25, 1e-6);
  EXPECT_NEAR(sol.y(1), 4.0, 1e-5);
}

TEST(SdpSolver, ReportsInfeasibleLmiWithoutExiting) {
  rt::LmiProblem p;
  const int x = p.add_scalar("x");
  p.add_bounds(x, 1.0, -1.0);  // 1 <= x <= -1
  const auto sol = rt::solve_lmi(p);
  EXPECT_FALSE(sol.solved());
  EXPECT_EQ(sol.status, rt::SdpStatus::DualInfeasible) << sol.message;
  EXPECT_FALSE(sol.message.empty());
}

TEST(SdpSolver, RejectsMalformedProblemsWithMessageInsteadOfExit) {
  struct Case {
    const char* what;
    rt::SdpProblem p;
  };
  std::vector<Case> cases;
  auto base = max_eigenvalue_primal();
  {
    auto p = base;
    p.c[0] = m2(2, 1, 0, 2);
    cases.push_back({"not symmetric", p});
  }
  {
    auto p = base;
    p.c[0](0, 0) = std::nan("");
    cases.push_back({"non-finite", p});
  }
  {
    auto p = base;
    p.constraints[0].blocks[0].second.setZero();
    cases.push_back({"no nonzero entry", p});
  }
  {
    auto p = base;
    p.constraints[0].blocks[0].first = 3;
    cases.push_back({"out of range", p});
  }
  {
    auto p = base;
    p.constraints[0].blocks[0].second = Mat::Identity(3, 3);
    cases.push_back({"expected", p});
  }
  {
    auto p = base;
    p.blocks.clear();
    p.c.clear();
    cases.push_back({"no blocks", p});
  }
  {
    auto p = base;
    p.blocks[0].size = 0;
    cases.push_back({"non-positive size", p});
  }
  {
    auto p = base;
    p.blocks[0].kind = rt::SdpBlockKind::Diagonal;
    cases.push_back({"diagonal", p});
  }
  {
    auto p = base;
    p.constraints.clear();
    cases.push_back({"no constraints", p});
  }
  {
    auto p = base;
    p.constraints[0].rhs = INFINITY;
    cases.push_back({"non-finite right-hand side", p});
  }
  for (const auto& c : cases) {
    const auto sol = rt::solve_sdp(c.p);
    EXPECT_EQ(sol.status, rt::SdpStatus::InvalidProblem) << c.what;
    EXPECT_EQ(sol.csdp_code, -1) << c.what;
    EXPECT_NE(sol.message.find(c.what), std::string::npos) << c.what << " -> " << sol.message;
  }
}

TEST(SdpSolver, RejectsLmiVariableThatAppearsInNoConstraint) {
  rt::LmiProblem p = bounded_lmi();
  p.add_scalar("unused");
  const auto sol = rt::solve_lmi(p);
  EXPECT_EQ(sol.status, rt::SdpStatus::InvalidProblem);
  EXPECT_NE(sol.message.find("unused"), std::string::npos) << sol.message;
}

TEST(SdpSolver, WritesNothingToStdout) {
  testing::internal::CaptureStdout();
  const auto a = rt::solve_sdp(max_eigenvalue_primal());
  const auto b = rt::solve_lmi(bounded_lmi());
  rt::SdpProblem bad = max_eigenvalue_primal();
  bad.c[0] = m2(1, 2, 3, 4);
  const auto c = rt::solve_sdp(bad);
  std::fflush(stdout);
  const std::string out = testing::internal::GetCapturedStdout();
  EXPECT_TRUE(a.solved());
  EXPECT_TRUE(b.solved());
  EXPECT_EQ(c.status, rt::SdpStatus::InvalidProblem);
  EXPECT_EQ(out, "");
}

TEST(SdpSolver, IgnoresParamCsdpInWorkingDirectory) {
  namespace fs = std::filesystem;
  const fs::path old = fs::current_path();
  const fs::path dir = fs::temp_directory_path() / ("railcosim_param_csdp_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  {
    // A hostile parameter file: one iteration and verbose output, if CSDP were to read it.
    std::ofstream f(dir / "param.csdp");
    f << "axtol=1.0e-8\natytol=1.0e-8\nobjtol=1.0e-8\npinftol=1.0e8\ndinftol=1.0e8\nmaxiter=1\n"
         "minstepfrac=0.90\nmaxstepfrac=0.97\nminstepp=1.0e-8\nminstepd=1.0e-8\nusexzgap=1\ntweakgap=0\n"
         "affine=0\nprintlevel=3\nperturbobj=1\nfastmode=0\n";
  }
  fs::current_path(dir);
  testing::internal::CaptureStdout();
  const auto sol = rt::solve_sdp(max_eigenvalue_primal());
  std::fflush(stdout);
  const std::string out = testing::internal::GetCapturedStdout();
  fs::current_path(old);
  fs::remove_all(dir);
  EXPECT_EQ(sol.status, rt::SdpStatus::Optimal) << sol.message;
  EXPECT_NEAR(sol.primal_objective, 3.0, 1e-6);
  EXPECT_EQ(out, "");
}

TEST(SdpSolver, TwoParallelThreadsGiveIdenticalAnswers) {
  const rt::LmiProblem p = bounded_lmi();
  const rt::SdpSolution ref = rt::solve_lmi(p);
  ASSERT_TRUE(ref.solved());
  constexpr int kRuns = 40;
  std::vector<rt::SdpSolution> r1(kRuns), r2(kRuns);
  std::thread t1([&] {
    for (auto& s : r1) s = rt::solve_lmi(p);
  });
  std::thread t2([&] {
    for (auto& s : r2) s = rt::solve_sdp(max_eigenvalue_primal());
  });
  t1.join();
  t2.join();
  const rt::SdpSolution ref2 = rt::solve_sdp(max_eigenvalue_primal());
  for (int i = 0; i < kRuns; ++i) {
    ASSERT_EQ(r1[static_cast<size_t>(i)].status, ref.status);
    EXPECT_EQ(r1[static_cast<size_t>(i)].y, ref.y);
    EXPECT_EQ(r1[static_cast<size_t>(i)].primal_objective, ref.primal_objective);
    ASSERT_EQ(r2[static_cast<size_t>(i)].status, ref2.status);
    EXPECT_EQ(r2[static_cast<size_t>(i)].y, ref2.y);
    EXPECT_EQ(r2[static_cast<size_t>(i)].x[0], ref2.x[0]);
  }
}
