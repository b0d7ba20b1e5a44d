// The optional parts of the armtune binary that bring heavy shared libraries with them live in
// modules it opens only for the commands that need them: armtune_mpi.so (--mpi, Open MPI) and
// armtune_curve_fit.so (curve fits, Ceres). A module sits beside the binary (the build tree) or
// in <libdir>/armtune (ARMTUNE_MODULE_DIR, relative to the binary's folder, after
// `cmake --install`). Private to cli/.
#pragma once

#include <string>

namespace armtune::cli {

// The module's entry point `symbol`, the module opened with dlopen `flags` once per process;
// throws ConfigError "<what>: cannot load the module <file> (<why>)" — a missing module is a
// broken installation, refused before any work.
void* module_symbol(const std::string& file, const char* symbol, int flags, const std::string& what);

}  // namespace armtune::cli
