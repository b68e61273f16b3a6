#pragma once
// RAII owners for the SUNDIALS 6 objects used by the CVODES and ARKODE integrators, and the state
// shared by their C callbacks (private to marmot_dynamics).
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>

#include <cstdlib>
#include <exception>
#include <memory>
#include <stdexcept>
#include <string>

#include "marmot/dynamics/integrator.hpp"

namespace marmot::detail {

class SundialsContext {
 public:
  SundialsContext() {
    if (SUNContext_Create(nullptr, &ctx_) != 0 || ctx_ == nullptr)
      throw std::runtime_error("SUNDIALS: SUNContext_Create failed");
  }
  ~SundialsContext() { SUNContext_Free(&ctx_); }
  SundialsContext(const SundialsContext&) = delete;
  SundialsContext& operator=(const SundialsContext&) = delete;
  operator SUNContext() const { return ctx_; }

 private:
  SUNContext ctx_ = nullptr;
};

struct NVectorDeleter {
  void operator()(N_Vector v) const { N_VDestroy(v); }
};
using NVectorPtr = std::unique_ptr<std::remove_pointer_t<N_Vector>, NVectorDeleter>;

inline NVectorPtr makeVector(long n, SUNContext ctx) {
  NVectorPtr v(N_VNew_Serial(n, ctx));
  if (!v) throw std::runtime_error("SUNDIALS: N_VNew_Serial failed");
  return v;
}
inline Eigen::Map<VecX<double>> view(N_Vector v) {
  return Eigen::Map<VecX<double>>(N_VGetArrayPointer(v), N_VGetLength(v));
}

/// An array of `count` vectors cloned from a template (N_VCloneVectorArray).
class NVectorArray {
 public:
  NVectorArray(int count, N_Vector like) : count_(count) {
    if (count > 0) {
      data_ = N_VCloneVectorArray(count, like);
      if (data_ == nullptr) throw std::runtime_error("SUNDIALS: N_VCloneVectorArray failed");
    }
  }
  ~NVectorArray() {
    if (data_ != nullptr) N_VDestroyVectorArray(data_, count_);
  }
  NVectorArray(const NVectorArray&) = delete;
  NVectorArray& operator=(const NVectorArray&) = delete;
  N_Vector* data() const { return data_; }
  N_Vector operator[](int i) const { return data_[i]; }

 private:
  int count_;
  N_Vector* data_ = nullptr;
};

struct MatrixDeleter {
  void operator()(SUNMatrix m) const { SUNMatDestroy(m); }
};
using MatrixPtr = std::unique_ptr<std::remove_pointer_t<SUNMatrix>, MatrixDeleter>;
struct LinearSolverDeleter {
  void operator()(SUNLinearSolver s) const { SUNLinSolFree(s); }
};
using LinearSolverPtr = std::unique_ptr<std::remove_pointer_t<SUNLinearSolver>, LinearSolverDeleter>;

/// Integrator memory (CVodeCreate / ERKStepCreate) with its free function.
template <void (*Free)(void**)>
class SolverMemory {
 public:
  explicit SolverMemory(void* mem) : mem_(mem) {
    if (mem_ == nullptr) throw std::runtime_error("SUNDIALS: creating the integrator memory failed");
  }
  ~SolverMemory() { Free(&mem_); }
  SolverMemory(const SolverMemory&) = delete;
  SolverMemory& operator=(const SolverMemory&) = delete;
  void* get() const { return mem_; }

 private:
  void* mem_;
};

/// The flag name from SUNDIALS (a malloc'ed string the caller frees).
inline std::string takeFlagName(char* name) {
  std::string s = name != nullptr ? name : "unknown flag";
  std::free(name);
  return s;
}

/// Throws std::runtime_error "<integrator>: <call> failed with <flag name>" for a negative SUNDIALS
/// return flag; `flag_name` is the module's GetReturnFlagName.
inline void throwOnFailure(int flag, const char* integrator, const char* call, char* (*flag_name)(long int)) {
  if (flag >= 0) return;
  throw std::runtime_error(std::string(integrator) + ": " + call + " failed with " + takeFlagName(flag_name(flag)));
}

/// What the C callbacks see through user_data: the step's inputs, scratch space, and the first
/// error met (a C++ exception cannot cross the C code, so it is stored and rethrown afterwards).
struct StepProblem {
  const OdeSystem& ode;
  const VecX<double>& u;
  const VecX<double>& p;
  double dt;
  VecX<double> x, f;
  OdeJacobians J;
  std::exception_ptr fatal;      ///< unexpected exception from the ODE: rethrown as is
  std::string recoverable_note;  ///< last recoverable rhs failure (non-finite value), for messages
  std::string solver_message;    ///< last message from the SUNDIALS error handler

  /// Evaluates f (and its Jacobians if `with_jacobians`) at y. Returns 0, 1 (recoverable: non-finite
  /// state or rhs value, the solver may retry with a smaller step) or -1 (fatal, stored).
  int evaluate(N_Vector y, bool with_jacobians) {
    x = view(y);
    try {
      if (!x.allFinite()) {
        recoverable_note = "the solver reached a non-finite state";
        return 1;
      }
      if (with_jacobians) {
        ode.jacobians(x, u, p, J);
      } else {
        ode.rhs(x, u, p, f);
      }
      return 0;
    } catch (const std::domain_error& e) {
      recoverable_note = e.what();
      return 1;
    } catch (...) {
      fatal = std::current_exception();
      return -1;
    }
  }
};

inline void recordSolverMessage(int error_code, const char* module, const char* function, char* msg,
                                void* user_data) {
  if (error_code > 0) return;  // warnings (e.g. t + h == t) are not errors
  auto* problem = static_cast<StepProblem*>(user_data);
  problem->solver_message = std::string(module ? module : "") + "/" + (function ? function : "") + ": " +
                            (msg ? msg : "");
}

/// The options every SUNDIALS integrator shares: positive tolerances and step budget, or an
/// std::invalid_argument naming the integrator and the value.
inline void checkSundialsOptions(const char* integrator, double rtol, double atol, long max_steps) {
  if (!(rtol > 0.0) || !(atol > 0.0))
    throw std::invalid_argument(std::string(integrator) + ": rtol and atol must be positive (got rtol = " +
                                std::to_string(rtol) + ", atol = " + std::to_string(atol) + ")");
  if (max_steps <= 0)
    throw std::invalid_argument(std::string(integrator) + ": max_steps must be positive, got " +
                                std::to_string(max_steps));
}

}  // namespace marmot::detail
