#include "synthesis/csdp_solver.h"

extern "C" {
#include <csdp/declarations.h>
}

#include <algorithm>
#include <cstdlib>
#include <mutex>
#include <new>
#include <sstream>

namespace railcosim::synthesis {

const char* to_string(SdpStatus s) {
  switch (s) {
    case SdpStatus::Optimal: return "optimal";
    case SdpStatus::PrimalInfeasible: return "primal infeasible";
    case SdpStatus::DualInfeasible: return "dual infeasible";
    case SdpStatus::ReducedAccuracy: return "solved to reduced accuracy";
    case SdpStatus::NotConverged: return "not converged";
    case SdpStatus::NumericalFailure: return "numerical failure";
    case SdpStatus::InvalidProblem: return "invalid problem";
  }
  return "unknown";
}

namespace {

// The one piece of process-wide state in railcosim: CSDP 6.2 keeps static work data inside the
// library (measured: two sdp() calls in parallel threads crash), so every call into libsdp is
// serialised through this mutex. It protects the library, not any state of ours.
std::mutex& csdp_mutex() {
  static std::mutex m;
  return m;
}

template <class T>
T* alloc_array(size_t count) {
  // CSDP frees with free(), so we allocate with malloc. calloc zero-fills.
  void* p = std::calloc(count, sizeof(T));
  if (p == nullptr) throw std::bad_alloc();
  return static_cast<T*>(p);
}

// Owns every CSDP allocation of one solve; frees them in the destructor, whatever happens.
struct CsdpCall {
  int n = 0;
  int k = 0;
  blockmatrix C{0, nullptr};
  double* a = nullptr;
  constraintmatrix* constraints = nullptr;
  blockmatrix X{0, nullptr}, Z{0, nullptr};
  double* y = nullptr;

  blockmatrix work1{0, nullptr}, work2{0, nullptr}, work3{0, nullptr};
  blockmatrix bestx{0, nullptr}, bestz{0, nullptr}, cholxinv{0, nullptr}, cholzinv{0, nullptr};
  blockmatrix Zi{0, nullptr}, dZ{0, nullptr}, dX{0, nullptr};
  double* besty = nullptr;
  double* workvec[8] = {};
  double* diagO = nullptr;
  double* rhs = nullptr;
  double* dy = nullptr;
  double* dy1 = nullptr;
  double* Fp = nullptr;
  double* O = nullptr;
  sparseblock** byblocks = nullptr;
  constraintmatrix fill{nullptr};

  CsdpCall() = default;
  CsdpCall(const CsdpCall&) = delete;
  CsdpCall& operator=(const CsdpCall&) = delete;

  static void free_blocks(blockmatrix& m) {
    if (m.blocks != nullptr) free_mat(m);
    m.blocks = nullptr;
  }
  static void free_packed(blockmatrix& m) {
    if (m.blocks != nullptr) free_mat_packed(m);
    m.blocks = nullptr;
  }
  static void free_list(sparseblock* p) {
    while (p != nullptr) {
      sparseblock* next = p->next;
      std::free(p->entries);
      std::free(p->iindices);
      std::free(p->jindices);
      std::free(p);
      p = next;
    }
  }

  ~CsdpCall() {
    free_blocks(work1);
    free_blocks(work2);
    free_blocks(work3);
    free_packed(bestx);
    free_packed(bestz);
    free_packed(cholxinv);
    free_packed(cholzinv);
    free_blocks(Zi);
    free_blocks(dZ);
    free_blocks(dX);
    std::free(besty);
    for (double* w : workvec) std::free(w);
    std::free(diagO);
    std::free(rhs);
    std::free(dy);
    std::free(dy1);
    std::free(Fp);
    std::free(O);
    std::free(byblocks);
    free_list(fill.blocks);
    free_blocks(X);
    free_blocks(Z);
    std::free(y);
    if (constraints != nullptr) {
      for (int i = 1; i <= k; ++i) free_list(constraints[i].blocks);
      std::free(constraints);
    }
    std::free(a);
    if (C.blocks != nullptr) {
      for (int b = 1; b <= C.nblocks; ++b) {
        // union: vec and mat alias the same pointer
        std::free(C.blocks[b].data.mat);
      }
      std::free(C.blocks);
    }
  }
};

void build_problem(const SdpProblem& p, CsdpCall& call) {
  const int nb = static_cast<int>(p.blocks.size());
  call.n = p.dimension();
  call.k = static_cast<int>(p.constraints.size());
  call.C.nblocks = nb;
  call.C.blocks = alloc_array<blockrec>(static_cast<size_t>(nb) + 1);
  for (int b = 1; b <= nb; ++b) {
    const auto& blk = p.blocks[static_cast<size_t>(b - 1)];
    const Eigen::MatrixXd& c = p.c[static_cast<size_t>(b - 1)];
    blockrec& rec = call.C.blocks[b];
    rec.blocksize = blk.size;
    if (blk.kind == SdpBlockKind::Diagonal) {
      rec.blockcategory = DIAG;
      rec.data.vec = alloc_array<double>(static_cast<size_t>(blk.size) + 1);
      for (int i = 1; i <= blk.size; ++i) rec.data.vec[i] = c(i - 1, i - 1);
    } else {
      rec.blockcategory = MATRIX;
      rec.data.mat = alloc_array<double>(static_cast<size_t>(blk.size) * static_cast<size_t>(blk.size));
      for (int j = 1; j <= blk.size; ++j)
        for (int i = 1; i <= blk.size; ++i) {
          // exact symmetry: CSDP's own check compares bitwise
          rec.data.mat[ijtok(i, j, blk.size)] = 0.5 * (c(i - 1, j - 1) + c(j - 1, i - 1));
        }
    }
  }
  call.a = alloc_array<double>(static_cast<size_t>(call.k) + 1);
  call.constraints = alloc_array<constraintmatrix>(static_cast<size_t>(call.k) + 1);
  for (int i = 1; i <= call.k; ++i) {
    const auto& con = p.constraints[static_cast<size_t>(i - 1)];
    call.a[i] = con.rhs;
    auto order = con.blocks;
    std::sort(order.begin(), order.end(), [](const auto& l, const auto& r) { return l.first > r.first; });
    for (const auto& [b0, m] : order) {
      const int size = p.blocks[static_cast<size_t>(b0)].size;
      int count = 0;
      for (int j = 0; j < size; ++j)
        for (int ii = 0; ii <= j; ++ii)
          if (0.5 * (m(ii, j) + m(j, ii)) != 0.0) ++count;
      if (count == 0) continue;
      auto* sb = alloc_array<sparseblock>(1);
      sb->entries = alloc_array<double>(static_cast<size_t>(count) + 1);
      sb->iindices = alloc_array<int>(static_cast<size_t>(count) + 1);
      sb->jindices = alloc_array<int>(static_cast<size_t>(count) + 1);
      int e = 0;
      for (int j = 0; j < size; ++j)
        for (int ii = 0; ii <= j; ++ii) {
          const double v = 0.5 * (m(ii, j) + m(j, ii));
          if (v == 0.0) continue;
          ++e;
          sb->entries[e] = v;
          sb->iindices[e] = ii + 1;
          sb->jindices[e] = j + 1;
        }
      sb->numentries = count;
      sb->blocknum = b0 + 1;
      sb->blocksize = size;
      sb->constraintnum = i;
      sb->next = call.constraints[i].blocks;
      sb->nextbyblock = nullptr;
      call.constraints[i].blocks = sb;
    }
  }
}

// The preparation easy_sdp() does before sdp(), minus initparams() (reads ./param.csdp and
// defaults to printlevel 1), minus the checks that exit() (validate() covers them), minus printing.
void prepare_workspace(CsdpCall& c) {
  const size_t big = static_cast<size_t>(std::max(c.n, c.k)) + 1;
  const size_t kk = static_cast<size_t>(c.k) + 1;
  alloc_mat(c.C, &c.work1);
  alloc_mat(c.C, &c.work2);
  alloc_mat(c.C, &c.work3);
  alloc_mat_packed(c.C, &c.bestx);
  alloc_mat_packed(c.C, &c.bestz);
  alloc_mat_packed(c.C, &c.cholxinv);
  alloc_mat_packed(c.C, &c.cholzinv);
  c.besty = alloc_array<double>(kk);
  for (double*& w : c.workvec) w = alloc_array<double>(big);
  c.diagO = alloc_array<double>(big);
  c.rhs = alloc_array<double>(kk);
  c.dy = alloc_array<double>(kk);
  c.dy1 = alloc_array<double>(kk);
  c.Fp = alloc_array<double>(kk);
  const size_t ldam = (c.k % 2 == 0) ? static_cast<size_t>(c.k) + 1 : static_cast<size_t>(c.k);
  c.O = alloc_array<double>(ldam * ldam);
  alloc_mat(c.C, &c.Zi);
  alloc_mat(c.C, &c.dZ);
  alloc_mat(c.C, &c.dX);

  // Dense/sparse flag per constraint block (CSDP's own heuristic) and the by-block chains.
  const double k = c.k;
  for (int i = 1; i <= c.k; ++i)
    for (sparseblock* p = c.constraints[i].blocks; p != nullptr; p = p->next) {
      const double ne = p->numentries, bs = p->blocksize;
      p->issparse = (k * k * ne * ne > 0.125 * k * bs * bs * bs && p->numentries > 5) ? 0 : 1;
      if (c.C.blocks[p->blocknum].blockcategory == DIAG) p->issparse = 1;
      p->nextbyblock = nullptr;
    }
  c.byblocks = alloc_array<sparseblock*>(static_cast<size_t>(c.C.nblocks) + 1);
  std::vector<sparseblock*> last(static_cast<size_t>(c.C.nblocks) + 1, nullptr);
  for (int i = 1; i <= c.k; ++i)
    for (sparseblock* p = c.constraints[i].blocks; p != nullptr; p = p->next) {
      const auto b = static_cast<size_t>(p->blocknum);
      if (last[b] == nullptr)
        c.byblocks[b] = p;
      else
        last[b]->nextbyblock = p;
      last[b] = p;
    }
  makefill(c.k, c.C, c.constraints, &c.fill, c.work1, 0);
  sort_entries(c.k, c.C, c.constraints);
}

Eigen::MatrixXd block_to_eigen(const blockrec& rec) {
  const int s = rec.blocksize;
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(s, s);
  if (rec.blockcategory == DIAG) {
    for (int i = 1; i <= s; ++i) m(i - 1, i - 1) = rec.data.vec[i];
  } else {
    for (int j = 1; j <= s; ++j)
      for (int i = 1; i <= s; ++i) m(i - 1, j - 1) = rec.data.mat[ijtok(i, j, s)];
  }
  return m;
}

SdpStatus status_from_code(int code) {
  switch (code) {
    case 0: return SdpStatus::Optimal;
    case 1: return SdpStatus::PrimalInfeasible;
    case 2: return SdpStatus::DualInfeasible;
    case 3: return SdpStatus::ReducedAccuracy;
    case 4: case 5: case 6: case 7: return SdpStatus::NotConverged;
    default: return SdpStatus::NumericalFailure;
  }
}

const char* code_text(int code) {
  switch (code) {
    case 0: return "SDP solved";
    case 1: return "primal infeasible (certificate in y, Z)";
    case 2: return "dual infeasible: the LMI system has no solution (certificate in X)";
    case 3: return "solved with reduced accuracy";
    case 4: return "maximum iterations reached";
    case 5: return "stuck at edge of primal feasibility";
    case 6: return "stuck at edge of dual feasibility";
    case 7: return "lack of progress";
    case 8: return "X, Z or O was singular";
    case 9: return "NaN or Inf detected";
    default: return "unknown CSDP return code";
  }
}

}  // namespace

SdpSolution solve_sdp(const SdpProblem& problem, const SdpSolverOptions& options) {
  SdpSolution sol;
  if (auto why = problem.validate()) {
    sol.message = "invalid SDP, CSDP not called: " + *why;
    return sol;
  }
  if (!(options.axtol > 0) || !(options.atytol > 0) || !(options.objtol > 0) || !(options.pinftol > 0) ||
      !(options.dinftol > 0) || options.maxiter <= 0) {
    sol.message = "invalid solver options: tolerances and maxiter must be positive";
    return sol;
  }
  paramstruc params{};
  params.axtol = options.axtol;
  params.atytol = options.atytol;
  params.objtol = options.objtol;
  params.pinftol = options.pinftol;
  params.dinftol = options.dinftol;
  params.maxiter = options.maxiter;
  params.minstepfrac = 0.90;  // CSDP defaults from initparams()
  params.maxstepfrac = 0.97;
  params.minstepp = 1.0e-8;
  params.minstepd = 1.0e-8;
  params.usexzgap = 1;
  params.tweakgap = 0;
  params.affine = 0;
  params.perturbobj = 1;
  params.fastmode = 0;

  try {
    const std::lock_guard<std::mutex> lock(csdp_mutex());
    CsdpCall call;
    build_problem(problem, call);
    initsoln(call.n, call.k, call.C, call.a, call.constraints, &call.X, &call.y, &call.Z);
    prepare_workspace(call);
    double pobj = 0.0, dobj = 0.0;
    const int ret = sdp(call.n, call.k, call.C, call.a, 0.0, call.constraints, call.byblocks, call.fill,
                        call.X, call.y, call.Z, call.cholxinv, call.cholzinv, &pobj, &dobj, call.work1,
                        call.work2, call.work3, call.workvec[0], call.workvec[1], call.workvec[2],
                        call.workvec[3], call.workvec[4], call.workvec[5], call.workvec[6], call.workvec[7],
                        call.diagO, call.bestx, call.besty, call.bestz, call.Zi, call.O, call.rhs, call.dZ,
                        call.dX, call.dy, call.dy1, call.Fp, 0, params);
    sol.csdp_code = ret;
    sol.status = status_from_code(ret);
    sol.primal_objective = pobj;
    sol.dual_objective = dobj;
    sol.y.resize(call.k);
    for (int i = 1; i <= call.k; ++i) sol.y(i - 1) = call.y[i];
    for (int b = 1; b <= call.C.nblocks; ++b) {
      sol.x.push_back(block_to_eigen(call.X.blocks[b]));
      sol.z.push_back(block_to_eigen(call.Z.blocks[b]));
    }
    std::ostringstream msg;
    msg << "CSDP: " << code_text(ret) << " (code " << ret << ")";
    sol.message = msg.str();
  } catch (const std::bad_alloc&) {
    sol.status = SdpStatus::NumericalFailure;
    sol.message = "out of memory while preparing the CSDP problem";
  }
  return sol;
}

SdpSolution solve_lmi(const LmiProblem& problem, const SdpSolverOptions& options) {
  SdpProblem sdp_problem;
  if (auto why = problem.to_sdp(sdp_problem)) {
    SdpSolution sol;
    sol.message = "invalid LMI problem, CSDP not called: " + *why;
    return sol;
  }
  return solve_sdp(sdp_problem, options);
}

}  // namespace railcosim::synthesis
