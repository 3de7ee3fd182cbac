#include "stability/lmi_solver.h"

#include <csdp/declarations.h>
#include <dlfcn.h>
#include <fcntl.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <new>
#include <stdexcept>

namespace slung {
namespace {

template <typename T>
T* Allocate(size_t count) {
  // CSDP frees its problem data with free(): allocate with malloc.
  void* p = std::calloc(count, sizeof(T));
  if (p == nullptr) throw std::bad_alloc();
  return static_cast<T*>(p);
}

void Validate(const LmiProblem& p) {
  const size_t k = static_cast<size_t>(p.cost.size());
  if (p.block_sizes.empty() || k == 0) throw std::invalid_argument("SolveLmi: empty problem");
  if (p.constant.size() != p.block_sizes.size() || p.coefficients.size() != k) {
    throw std::invalid_argument("SolveLmi: inconsistent numbers of blocks or variables");
  }
  auto check = [&](const Eigen::MatrixXd& m, int size) {
    if (m.rows() != size || m.cols() != size) throw std::invalid_argument("SolveLmi: block size");
    if ((m - m.transpose()).cwiseAbs().maxCoeff() > 0.0) {
      throw std::invalid_argument("SolveLmi: matrices must be symmetric");
    }
  };
  for (size_t b = 0; b < p.block_sizes.size(); ++b) check(p.constant[b], p.block_sizes[b]);
  for (size_t i = 0; i < k; ++i) {
    if (p.coefficients[i].size() != p.block_sizes.size()) {
      throw std::invalid_argument("SolveLmi: inconsistent numbers of blocks");
    }
    for (size_t b = 0; b < p.block_sizes.size(); ++b) {
      check(p.coefficients[i][b], p.block_sizes[b]);
    }
  }
}

// Runs `f` with file descriptor 1 sent to /dev/null: CSDP prints its iteration log with printf
// and offers no switch through easy_sdp. The mutex keeps concurrent solves from interleaving
// the redirection.
template <typename F>
int Silently(F f) {
  static std::mutex mutex;
  std::lock_guard<std::mutex> lock(mutex);
  std::fflush(stdout);
  const int saved = dup(1);
  const int null = open("/dev/null", O_WRONLY);
  if (saved >= 0 && null >= 0) dup2(null, 1);
  const int result = f();
  std::fflush(stdout);
  if (saved >= 0) {
    dup2(saved, 1);
    close(saved);
  }
  if (null >= 0) close(null);
  return result;
}

// CSDP, with its LAPACK, BLAS and gfortran, is loaded on the first solve rather than linked:
// only the commands that certify stability pay for loading and relocating those five
// libraries, not every start of slung. The declarations still come from CSDP's header, so a
// changed signature fails to compile. The soname is the one Debian's libsdp0 ships (the
// top-level CMakeLists.txt checks it).
constexpr const char* kCsdpLibrary = "libsdp.so.0";

struct Csdp {
  decltype(&::initsoln) initsoln = nullptr;
  decltype(&::easy_sdp) easy_sdp = nullptr;
  decltype(&::free_prob) free_prob = nullptr;
};

void* CsdpSymbol(void* library, const char* name) {
  void* symbol = dlsym(library, name);
  if (symbol == nullptr) {
    throw std::runtime_error(std::string("SolveLmi: ") + kCsdpLibrary + " has no " + name);
  }
  return symbol;
}

const Csdp& LoadCsdp() {
  static const Csdp csdp = [] {
    // Never closed: the functions stay valid for the life of the process.
    void* library = dlopen(kCsdpLibrary, RTLD_NOW | RTLD_LOCAL);
    if (library == nullptr) {
      const char* why = dlerror();
      throw std::runtime_error(std::string("SolveLmi: cannot load CSDP (") + kCsdpLibrary +
                               ", Debian package libsdp0): " + (why ? why : "unknown error"));
    }
    Csdp c;
    c.initsoln = reinterpret_cast<decltype(c.initsoln)>(CsdpSymbol(library, "initsoln"));
    c.easy_sdp = reinterpret_cast<decltype(c.easy_sdp)>(CsdpSymbol(library, "easy_sdp"));
    c.free_prob = reinterpret_cast<decltype(c.free_prob)>(CsdpSymbol(library, "free_prob"));
    return c;
  }();
  return csdp;
}

const char* Describe(int status) {
  switch (status) {
    case 0:
      return "solved";
    case 1:
      return "primal infeasible: the objective is unbounded below";
    case 2:
      return "dual infeasible: the linear matrix inequalities have no solution";
    case 3:
      return "solved to reduced accuracy";
    case 4:
      return "maximum iterations reached";
    case 5:
      return "stuck at the edge of primal feasibility";
    case 6:
      return "stuck at the edge of dual infeasibility";
    case 7:
      return "lack of progress";
    case 8:
      return "X, Z or O was singular";
    case 9:
      return "detected NaN or Inf values";
    default:
      return "solver failure";
  }
}

}  // namespace

LmiSolution SolveLmi(const LmiProblem& problem) {
  Validate(problem);
  const Csdp& csdp = LoadCsdp();
  const int nblocks = static_cast<int>(problem.block_sizes.size());
  const int k = static_cast<int>(problem.cost.size());
  int n = 0;
  for (int s : problem.block_sizes) n += s;

  blockmatrix c;
  c.nblocks = nblocks;
  c.blocks = Allocate<blockrec>(nblocks + 1);
  for (int b = 1; b <= nblocks; ++b) {
    const int size = problem.block_sizes[b - 1];
    c.blocks[b].blockcategory = MATRIX;
    c.blocks[b].blocksize = size;
    c.blocks[b].data.mat = Allocate<double>(static_cast<size_t>(size) * size);
    for (int i = 1; i <= size; ++i) {
      for (int j = 1; j <= size; ++j) {
        c.blocks[b].data.mat[ijtok(i, j, size)] = problem.constant[b - 1](i - 1, j - 1);
      }
    }
  }
  double* a = Allocate<double>(k + 1);
  for (int i = 1; i <= k; ++i) a[i] = problem.cost(i - 1);
  constraintmatrix* constraints = Allocate<constraintmatrix>(k + 1);
  for (int i = 1; i <= k; ++i) {
    constraints[i].blocks = nullptr;
    // Blocks are prepended, so insert the last block first to keep the list increasing.
    for (int b = nblocks; b >= 1; --b) {
      const Eigen::MatrixXd& f = problem.coefficients[i - 1][b - 1];
      const int size = problem.block_sizes[b - 1];
      int count = 0;
      for (int col = 0; col < size; ++col) {
        for (int row = 0; row <= col; ++row) count += f(row, col) != 0.0;
      }
      if (count == 0) continue;
      sparseblock* block = Allocate<sparseblock>(1);
      block->blocknum = b;
      block->blocksize = size;
      block->constraintnum = i;
      block->next = nullptr;
      block->nextbyblock = nullptr;
      block->numentries = count;
      block->entries = Allocate<double>(count + 1);
      block->iindices = Allocate<int>(count + 1);
      block->jindices = Allocate<int>(count + 1);
      int e = 1;
      for (int col = 0; col < size; ++col) {
        for (int row = 0; row <= col; ++row) {
          if (f(row, col) == 0.0) continue;
          block->iindices[e] = row + 1;
          block->jindices[e] = col + 1;
          block->entries[e] = f(row, col);
          ++e;
        }
      }
      block->next = constraints[i].blocks;
      constraints[i].blocks = block;
    }
  }
  blockmatrix x, z;
  double* y = nullptr;
  double pobj = 0.0, dobj = 0.0;
  LmiSolution out;
  out.status = Silently([&] {
    csdp.initsoln(n, k, c, a, constraints, &x, &y, &z);
    return csdp.easy_sdp(n, k, c, a, constraints, 0.0, &x, &y, &z, &pobj, &dobj);
  });
  out.message = Describe(out.status);
  out.y.resize(k);
  for (int i = 1; i <= k; ++i) out.y(i - 1) = y[i];
  out.objective = dobj;
  csdp.free_prob(n, k, c, a, constraints, x, y, z);
  return out;
}

}  // namespace slung
