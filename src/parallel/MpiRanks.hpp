// MPI's processes as blastsph's Ranks (core/Ranks.hpp): set up only when the executable was
// started by an MPI launcher (mpirun, mpiexec, srun), so that a plain `blastsph run` needs no MPI
// run-time and starts as fast as before.
#pragma once
#include <memory>

#include "core/Ranks.hpp"

namespace blastsph {

/// Under an MPI launcher: MPI_Init, and the world's ranks (finalised when the object goes);
/// otherwise nullptr.
std::unique_ptr<Ranks> startMpiIfLaunched(int& argc, char**& argv);

}  // namespace blastsph
