// The functions CVODES calls back (right-hand side, Jacobian, sensitivity right-hand side, switches)
// and the data they share with the driver. C code calls them, so no exception leaves them: an
// exception is kept in Callback::error for the driver to rethrow, and non-finite values are counted
// and reported to CVODES as a recoverable failure (it retries with a smaller step).
#pragma once

#include <exception>
#include <limits>
#include <vector>

#include "shockheat/generated_function.hpp"
#include "shockheat/model.hpp"
#include "shockheat/road_table.hpp"
#include "shockheat/sundials_compat.hpp"

namespace shockheat {

// What the callbacks read (the run's model, road, parameters, workspace) and report back.
struct Callback {
  const Model* model = nullptr;
  const RoadTable* road = nullptr;
  const double* p = nullptr;
  const double* d = nullptr;  // derived parameters of the run (Model::derive)
  Workspace* ws = nullptr;
  int nx = 0, np = 0;
  std::vector<int> plist;
  std::vector<double> jx, jp;  // jac_x (nx x nx), jac_p (nx x np) scratch, column-major
  std::vector<double> u;       // nu inputs at the time of the call (command defaults preset)
  std::exception_ptr error;    // an exception caught inside a callback, rethrown by the driver
  long nonfinite = 0;          // RHS / Jacobian evaluations that returned non-finite values
  double nonfinite_t = std::numeric_limits<double>::quiet_NaN();
  const char* nonfinite_fn = "";
};

// CVRhsFn, CVLsJacFn, CVSensRhsFn (all sensitivities at once) and CVRootFn with user data Callback.
int rhs_cb(sun::real t, N_Vector y, N_Vector ydot, void* data);
int jac_cb(sun::real t, N_Vector y, N_Vector fy, SUNMatrix J, void* data, N_Vector, N_Vector,
           N_Vector);
int sens_cb(int ns, sun::real t, N_Vector y, N_Vector ydot, N_Vector* yS, N_Vector* ySdot,
            void* data, N_Vector, N_Vector);
int roots_cb(sun::real t, N_Vector y, sun::real* g, void* data);

}  // namespace shockheat
