#include "fem/sparse_cholesky.h"

#include <omp.h>

#include <Eigen/SparseCholesky>
#include <cmath>
#include <limits>

#include "core/thread_count.h"

#ifdef BRAINSHIFT_HAVE_CHOLMOD
#include <Eigen/CholmodSupport>
#endif

namespace brainshift {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}

struct SparseCholesky::Impl {
#ifdef BRAINSHIFT_HAVE_CHOLMOD
  // Eigen's wrapper, with its symbolic factor readable (for the memory prediction).
  struct Cholmod : Eigen::CholmodDecomposition<Eigen::SparseMatrix<double>, Eigen::Lower> {
    const cholmod_factor* factor() const { return m_cholmodFactor; }
  };
  std::unique_ptr<Cholmod> llt;
#endif
  double factorBytes = kNaN, flops = kNaN;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower> ldlt;
  bool ldltAnalyzed = false, lastLlt = false, usedLdlt = false, useLdlt = false;
  bool simplicial = false;
  int shifts = 0;
  int threads = 0, usedThreads = 0;
  bool outOfMemory = false;

#ifdef BRAINSHIFT_HAVE_CHOLMOD
  // CHOLMOD's numeric factorisation under omp_set_num_threads(threads) (OpenBLAS's OpenMP
  // build takes its thread count from it), restored afterwards. Automatic: one thread for
  // small factorisations, where extra threads spin between CHOLMOD's many small BLAS calls
  // and slow it down; all threads for large ones, where they gain.
  void factorizeWithThreads(const Eigen::SparseMatrix<double>& K) {
    const int saved = omp_get_max_threads();
    usedThreads = threads > 0 ? threads : (flops < kThreadedFactorFlops ? 1 : saved);
    omp_set_num_threads(usedThreads);
    llt->factorize(K);
    omp_set_num_threads(saved);
    // Eigen reports Success unless CHOLMOD found a non-positive pivot; out of memory shows only here.
    if (llt->cholmod().status == CHOLMOD_OUT_OF_MEMORY) outOfMemory = true;
  }
#endif
};

SparseCholesky::SparseCholesky(int threads) : impl_(std::make_unique<Impl>()) {
  impl_->threads = threads > 0 ? usableThreadCount(threads, "NewtonOptions::factorThreads") : threads;
}
SparseCholesky::~SparseCholesky() = default;

double SparseCholesky::analyze(const Eigen::SparseMatrix<double>& K) {
  Impl& s = *impl_;
#ifdef BRAINSHIFT_HAVE_CHOLMOD
  if (!s.llt) {
    // Supernodal for large factors. Simplicial when CHOLMOD's own rule says so (flops /
    // nnz(L) below supernodal_switch, which Eigen's supernodal wrapper bypasses) or when the
    // factorisation is small (< 1e8 flops, tens of ms simplicial): there the many small BLAS
    // calls of the supernodal method cost more than the flops, and their threads far more
    // when other processes compete for the cores.
    s.llt = std::make_unique<Impl::Cholmod>();
    s.llt->cholmod().print = 0;  // "not positive definite" is an expected outcome here
    s.llt->setMode(Eigen::CholmodSupernodalLLt);
    s.llt->analyzePattern(K);
    const cholmod_common& cm = s.llt->cholmod();
    s.flops = cm.fl;
    s.simplicial = cm.fl < 1e8 || cm.fl < cm.supernodal_switch * cm.lnz;
    if (s.simplicial) {
      s.llt->setMode(Eigen::CholmodSimplicialLLt);
      s.llt->analyzePattern(K);
    }
    // values (+ row indices, simplicial); a supernodal factor stores its dense blocks.
    const cholmod_factor* L = s.llt->factor();
    if (!L || s.llt->cholmod().status < CHOLMOD_OK) {
      s.factorBytes = std::numeric_limits<double>::infinity();  // the analysis itself ran out of memory
      s.outOfMemory = true;
    } else {
      s.factorBytes = L->is_super ? 8.0 * static_cast<double>(L->xsize) : 12.0 * s.llt->cholmod().lnz;
    }
  }
#else
  (void)K;
#endif
  return s.factorBytes;
}

bool SparseCholesky::factorize(const Eigen::SparseMatrix<double>& K, bool allowIndefinite) {
  Impl& s = *impl_;
#ifdef BRAINSHIFT_HAVE_CHOLMOD
  if (!s.useLdlt) {
    analyze(K);
    if (s.outOfMemory) return false;
    s.factorizeWithThreads(K);
    if (s.outOfMemory) return false;
    if (s.llt->info() == Eigen::Success) {
      s.lastLlt = true;
      return true;
    }
    for (double sigma : {1e-3, 1e-2, 1e-1, 1.0}) {
      Eigen::SparseMatrix<double> Ks = K;  // lower triangle: the diagonal leads each column
      for (int c = 0; c < Ks.outerSize(); ++c) {
        double& d = Ks.valuePtr()[Ks.outerIndexPtr()[c]];
        d += sigma * std::abs(d);
      }
      s.factorizeWithThreads(Ks);
      if (s.outOfMemory) return false;
      if (s.llt->info() == Eigen::Success) {
        s.lastLlt = true;
        ++s.shifts;
        return true;
      }
    }
    if (!allowIndefinite) return false;
    s.useLdlt = true;  // K is indefinite (e.g. compressive geometric stiffness): LDLᵀ from now on
  }
#endif
  (void)allowIndefinite;
  if (!s.ldltAnalyzed) {
    s.ldlt.analyzePattern(K);
    s.ldltAnalyzed = true;
  }
  s.ldlt.factorize(K);
  s.lastLlt = false;
  s.usedLdlt = true;
  return s.ldlt.info() == Eigen::Success;
}

Eigen::VectorXd SparseCholesky::solve(const Eigen::VectorXd& b) const {
#ifdef BRAINSHIFT_HAVE_CHOLMOD
  if (impl_->lastLlt) return impl_->llt->solve(b);
#endif
  return impl_->ldlt.solve(b);
}

void SparseCholesky::preferCholesky() { impl_->useLdlt = false; }
double SparseCholesky::flops() const { return impl_->flops; }
double SparseCholesky::factorBytes() const { return impl_->factorBytes; }
bool SparseCholesky::outOfMemory() const { return impl_->outOfMemory; }
int SparseCholesky::factorThreads() const { return impl_->usedThreads; }
int SparseCholesky::shifts() const { return impl_->shifts; }

const char* SparseCholesky::name() const {
#ifdef BRAINSHIFT_HAVE_CHOLMOD
  const bool simplicial = impl_->simplicial;
  const char* llt = simplicial ? "CHOLMOD simplicial LLT" : "CHOLMOD supernodal LLT";
  if (!impl_->usedLdlt) return llt;
  return simplicial ? "CHOLMOD simplicial LLT + SimplicialLDLT fallback"
                    : "CHOLMOD supernodal LLT + SimplicialLDLT fallback";
#else
  return "SimplicialLDLT";
#endif
}

}  // namespace brainshift
