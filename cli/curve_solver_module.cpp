// The armtune binary's detail::solve_curve (analysis/curve_solver.hpp): the Ceres solve in the
// module armtune_curve_fit.so, opened on the first fit (module_loader.hpp), so the binary itself
// does not load Ceres's shared libraries. Because this object defines solve_curve, the linker
// takes no copy of curve_solver_ceres.cpp from the analysis library.
#include "curve_solver_module.hpp"

#include <dlfcn.h>

#include "armtune/analysis/curve_solver.hpp"
#include "module_loader.hpp"

namespace armtune {

namespace {

using Solve = void (*)(detail::CurveProblem&, detail::CurveSolution&);

Solve solver(const std::string& what) {
  return reinterpret_cast<Solve>(
      cli::module_symbol("armtune_curve_fit.so", "armtune_solve_curve", RTLD_NOW | RTLD_LOCAL, what));
}

}  // namespace

void detail::solve_curve(CurveProblem& problem, CurveSolution& solution) { solver("curve fit")(problem, solution); }

void cli::require_curve_fit(const std::string& command) { solver(command); }

}  // namespace armtune
