// Safe wrapper over CSDP 6.2 (Debian libsdp-dev).
//
// Why CSDP behind a lock rather than a hand-written interior-point method: CSDP is a mature,
// accurate primal–dual IPM (< 1 ms for the 10–30-dimensional LMIs of this project) and writing
// and validating our own IPM would cost far more than guarding CSDP's known hazards, which are
// all at its boundary:
//   * process-global state (two concurrent solves crash)  -> one process-wide mutex;
//   * exit() on malformed input                            -> SdpProblem::validate() first;
//   * stdout chatter and reading ./param.csdp              -> we never call easy_sdp() /
//     initparams(); the parameters are passed explicitly with printlevel 0.
// Callers get a result struct; nothing is printed, nothing exits, no file is read.
#pragma once

#include "synthesis/sdp_problem.h"

#include <Eigen/Dense>

#include <string>
#include <vector>

namespace railcosim::synthesis {

enum class SdpStatus {
  Optimal,           // CSDP code 0
  PrimalInfeasible,  // 1: certificate y with aᵀy = −1 (the LMI side is then unbounded/feasible)
  DualInfeasible,    // 2: the LMI system  Σ y_i A_i − C ⪰ 0  has no solution (certificate X)
  ReducedAccuracy,   // 3: solved, but only to reduced accuracy
  NotConverged,      // 4–7: max iterations / stuck / lack of progress
  NumericalFailure,  // 8–9: singular X, Z or O / NaN or Inf
  InvalidProblem,    // rejected by validation; CSDP was not called
};

const char* to_string(SdpStatus s);

struct SdpSolverOptions {
  double axtol = 1e-8;
  double atytol = 1e-8;
  double objtol = 1e-8;
  double pinftol = 1e8;
  double dinftol = 1e8;
  int maxiter = 100;
};

struct SdpSolution {
  SdpStatus status = SdpStatus::InvalidProblem;
  int csdp_code = -1;              // raw sdp() return code, −1 if not called
  double primal_objective = 0.0;  // tr(C X)
  double dual_objective = 0.0;    // aᵀy
  std::vector<Eigen::MatrixXd> x;  // primal X, per block (full symmetric)
  Eigen::VectorXd y;               // dual y (the LMI decision variables)
  std::vector<Eigen::MatrixXd> z;  // dual slack Z = Σ y_i A_i − C, per block
  std::string message;

  // Optimal or ReducedAccuracy: x, y, z hold a usable solution.
  [[nodiscard]] bool solved() const {
    return status == SdpStatus::Optimal || status == SdpStatus::ReducedAccuracy;
  }
};

// Solve the SDP. Thread-safe (serialised); never prints, never exits, never touches files.
SdpSolution solve_sdp(const SdpProblem& problem, const SdpSolverOptions& options = {});

// Convenience for LmiProblem: converts (reporting conversion failures as InvalidProblem),
// solves, and leaves the decision variables in y.
SdpSolution solve_lmi(const LmiProblem& problem, const SdpSolverOptions& options = {});

}  // namespace railcosim::synthesis
