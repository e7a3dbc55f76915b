#pragma once
/// Owners for the SUNDIALS 6 handles the reference solver uses. Declaration order in a class is
/// destruction order reversed: the context first, CVODE memory last.
#include <memory>
#include <string>
#include <type_traits>

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>
#include <sundials/sundials_nonlinearsolver.h>

#include "pendular/errors.hpp"

namespace pendular::sundials {

struct NVectorDeleter {
  void operator()(N_Vector v) const noexcept { N_VDestroy(v); }
};
struct NonlinearSolverDeleter {
  void operator()(SUNNonlinearSolver s) const noexcept { SUNNonlinSolFree(s); }
};
struct MatrixDeleter {
  void operator()(SUNMatrix m) const noexcept { SUNMatDestroy(m); }
};
struct LinearSolverDeleter {
  void operator()(SUNLinearSolver s) const noexcept { SUNLinSolFree(s); }
};
struct CvodeMemDeleter {
  void operator()(void* mem) const noexcept { CVodeFree(&mem); }
};
using NVectorPtr = std::unique_ptr<std::remove_pointer_t<N_Vector>, NVectorDeleter>;
using NonlinearSolverPtr = std::unique_ptr<std::remove_pointer_t<SUNNonlinearSolver>, NonlinearSolverDeleter>;
using MatrixPtr = std::unique_ptr<std::remove_pointer_t<SUNMatrix>, MatrixDeleter>;
using LinearSolverPtr = std::unique_ptr<std::remove_pointer_t<SUNLinearSolver>, LinearSolverDeleter>;
using CvodeMem = std::unique_ptr<void, CvodeMemDeleter>;

/// Throws NumericalError naming the function and its flag (and CVODE's own message) if flag < 0.
inline void check(int flag, const char* function, const std::string& diagnosis = {}) {
  if (flag < 0) {
    std::string message = std::string(function) + " failed with flag " + std::to_string(flag);
    if (!diagnosis.empty()) message += ": " + diagnosis;
    throw NumericalError(message);
  }
}

template <class P>
P check_ptr(P p, const char* function) {
  if (!p) throw NumericalError(std::string(function) + " returned NULL");
  return p;
}

class Context {
 public:
  Context() { check(SUNContext_Create(nullptr, &ctx_), "SUNContext_Create"); }
  ~Context() {
    if (ctx_) SUNContext_Free(&ctx_);
  }
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;
  operator SUNContext() const noexcept { return ctx_; }

 private:
  SUNContext ctx_ = nullptr;
};

}  // namespace pendular::sundials
