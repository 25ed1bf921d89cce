// Owners of the SUNDIALS objects of a CVODES run: each object is freed by its owner's destructor,
// with SUNDIALS's own destroy function. Members are destroyed in the reverse order of their
// declaration: declare the context first and the CVODE memory last.
#pragma once

#include <cvodes/cvodes.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>
#include <sundials/sundials_nonlinearsolver.h>
#include <sundials/sundials_nvector.h>

#include <memory>
#include <type_traits>

namespace shockheat {

struct ContextFree {
  void operator()(SUNContext c) const { SUNContext_Free(&c); }
};
struct VectorFree {
  void operator()(N_Vector v) const { N_VDestroy(v); }
};
struct MatrixFree {
  void operator()(SUNMatrix m) const { SUNMatDestroy(m); }
};
struct SolverFree {
  void operator()(SUNLinearSolver s) const { SUNLinSolFree(s); }
};
struct NonlinearSolverFree {
  void operator()(SUNNonlinearSolver s) const { SUNNonlinSolFree(s); }
};
struct CvodeFree {
  void operator()(void* mem) const { CVodeFree(&mem); }
};
using ContextPtr = std::unique_ptr<std::remove_pointer_t<SUNContext>, ContextFree>;
using VectorPtr = std::unique_ptr<std::remove_pointer_t<N_Vector>, VectorFree>;
using MatrixPtr = std::unique_ptr<std::remove_pointer_t<SUNMatrix>, MatrixFree>;
using SolverPtr = std::unique_ptr<std::remove_pointer_t<SUNLinearSolver>, SolverFree>;
using NonlinearSolverPtr =
    std::unique_ptr<std::remove_pointer_t<SUNNonlinearSolver>, NonlinearSolverFree>;
using CvodePtr = std::unique_ptr<void, CvodeFree>;

// The N_Vector array of the forward sensitivities (N_VCloneVectorArray / N_VDestroyVectorArray).
class VectorArray {
 public:
  VectorArray() = default;
  VectorArray(const VectorArray&) = delete;
  VectorArray& operator=(const VectorArray&) = delete;
  ~VectorArray() { reset(); }
  void reset(int n = 0, N_Vector like = nullptr) {
    if (v_ != nullptr) N_VDestroyVectorArray(v_, n_);
    v_ = nullptr;
    n_ = 0;
    if (n > 0) {
      v_ = N_VCloneVectorArray(n, like);  // null when out of memory: the caller checks get()
      n_ = v_ != nullptr ? n : 0;
    }
  }
  N_Vector* get() const { return v_; }
  N_Vector operator[](int i) const { return v_[i]; }

 private:
  int n_ = 0;
  N_Vector* v_ = nullptr;
};

}  // namespace shockheat
