cmake_minimum_required(VERSION 3.25)
project(blastsph VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()

option(BLASTSPH_TESTS "Build the test suite" ON)
option(BLASTSPH_BENCH "Build the benchmarks" ON)
option(BLASTSPH_SANITIZE "Build with ASan and UBSan" OFF)
# Off by default so that a build runs on any x86-64 machine; on (-march=native: AVX2/FMA on
# current CPUs) the slab runs about 7% faster (docs/benchmarks.md), and results differ from the
# portable build's in the last bits (fused multiply-adds).
option(BLASTSPH_NATIVE "Optimise for the build machine's CPU (-march=native)" OFF)
if(BLASTSPH_NATIVE)
  add_compile_options(-march=native)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED)
find_package(fmt REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 QUIET)

set(BLASTSPH_CORE_SOURCES
  src/core/Error.cpp
  src/core/Ranks.cpp
  src/io/DirectoryLock.cpp
  src/sph/NeighborGrid.cpp
  src/material/Jwl.cpp
  src/material/Material.cpp
  src/material/SolidEos.cpp
  src/material/DruckerPrager.cpp
  src/material/GradyKipp.cpp
  src/physics/StressSplit.cpp
  src/physics/ArtificialStress.cpp
  src/physics/SolidStress.cpp
  src/analysis/ExactRiemann.cpp
  src/analysis/ExactDetonation.cpp
  src/analysis/ExactCase.cpp
  src/analysis/Fragments.cpp
  src/analysis/RadialCracks.cpp
  src/analysis/FragmentsOutput.cpp
  src/analysis/SizeDistribution.cpp
  src/analysis/FragmentRun.cpp
  src/io/AtomicFile.cpp
  src/io/Vtu.cpp
  src/io/VtuReader.cpp
  src/io/TomlTable.cpp
  src/io/CaseReader.cpp
  src/io/CaseWarnings.cpp
  src/io/Shapes.cpp
  src/io/Json.cpp
  src/io/Checkpoint.cpp
  src/sim/Setup.cpp
  src/sim/Charges.cpp
  src/sim/DeckedLighting.cpp
  src/sim/SetupReport.cpp
  src/sim/Simulation.cpp
  src/sim/ParticleState.cpp
  src/sim/PairForces.cpp
  src/sim/GasPairForces.cpp
  src/sim/GradientCorrection.cpp
  src/sim/Run.cpp
  src/sim/Restart.cpp
  src/sim/Outputs.cpp
)
add_library(blastsph_core STATIC ${BLASTSPH_CORE_SOURCES})
# The pair loops' neighbour-block geometry (square roots, divisions, kernel polynomials) vectorises only
# when sqrt need not set errno and the selects may be computed unconditionally; neither changes a
# result (IEEE square root and division are correctly rounded either way; docs/benchmarks.md).
set_source_files_properties(src/sim/PairForces.cpp src/sim/GasPairForces.cpp src/sim/GradientCorrection.cpp PROPERTIES COMPILE_OPTIONS "-fno-math-errno;-fno-trapping-math")
target_include_directories(blastsph_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(blastsph_core PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX fmt::fmt tomlplusplus::tomlplusplus)
target_compile_options(blastsph_core PRIVATE -Wall -Wextra)
target_compile_definitions(blastsph_core PUBLIC BLASTSPH_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
if(BLASTSPH_SANITIZE)
  target_compile_options(blastsph_core PUBLIC -fsanitize=address,undefined -fno-omit-frame-pointer)
  target_link_options(blastsph_core PUBLIC -fsanitize=address,undefined)
endif()

add_executable(blastsph app/main.cpp)
target_link_libraries(blastsph PRIVATE blastsph_core)
# Several processes, on one machine or several (docs/design.md "Several machines"): with MPI found
# (Debian: libopenmpi-dev), `mpirun -np N blastsph run ...` distributes the pair loops; without a
# launcher the executable runs as one process, as without MPI. The core library never links MPI.
option(BLASTSPH_MPI "Build with MPI when it is found" ON)
if(BLASTSPH_MPI)
  find_package(MPI COMPONENTS CXX QUIET)
endif()
if(BLASTSPH_MPI AND MPI_CXX_FOUND)
  add_library(blastsph_mpi STATIC src/parallel/MpiRanks.cpp)
  target_link_libraries(blastsph_mpi PUBLIC blastsph_core MPI::MPI_CXX)
  target_compile_options(blastsph_mpi PRIVATE -Wall -Wextra)
  target_link_libraries(blastsph PRIVATE blastsph_mpi)
  target_compile_definitions(blastsph PRIVATE BLASTSPH_HAVE_MPI=1)
  find_program(BLASTSPH_MPIEXEC NAMES mpiexec mpirun)
  message(STATUS "blastsph: MPI ${MPI_CXX_VERSION} found; mpiexec: ${BLASTSPH_MPIEXEC}")
else()
  message(STATUS "blastsph: built without MPI (one process)")
endif()

option(BLASTSPH_FUZZ "Build the libFuzzer harnesses (clang)" OFF)
if(BLASTSPH_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(BLASTSPH_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(BLASTSPH_BENCH)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_subdirectory(bench)
  endif()
endif()
