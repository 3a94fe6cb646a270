// Checkpoint / restart files: a versioned binary snapshot of the complete particle state, the
// scalar simulation state and the Grady-Kipp flaw tables, restored bitwise (doubles are stored as
// their raw IEEE-754 bits).
//
// File layout (format version 1; all integers little-endian, doubles raw little-endian):
//   offset  0  char[8]  magic "BLASTSPH"
//           8  u32      format version (kCheckpointVersion)
//          12  u32      dimension D (1, 2, 3)
//          16  u64      total file size in bytes (checksum included): detects truncation early
//          24  u64      particle count N (= Particles::size())
//          32  u32      number of fields F
//              F x { u32 name length, name bytes, u32 element size in bytes, u64 element count }
//              F x raw data of the field (count x element size bytes; Eigen matrices column-major)
//              scalar state: f64 time, f64 dt, i64 steps,
//                            u64 n, n x { string key, f64 value },
//                            u64 n, n x { string key, string value }      (string = u64 length + bytes)
//              flaw tables:  u64 n, n x { u64 k, k x u64 offset, u64 m, m x f64 strain }
//              u64 checksum (checkpointHash64) of every byte before it
// The fields are the arrays visited by Particles<D>::forEachArray, in that order, under the stable
// names of checkpointFieldNames(); a reader refuses a file whose field list (names, element sizes,
// order) differs from its own. Every count is bounded by the bytes that remain in the file before
// anything is allocated, so a corrupted file can never trigger a huge allocation.
#pragma once
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "material/GradyKipp.hpp"
#include "sph/Particles.hpp"

namespace blastsph {

/// 2: adds the per-particle `body` (open joints); 3: adds `peakSpeed` (the peak particle velocity).
/// Files of earlier versions are refused.
inline constexpr std::uint32_t kCheckpointVersion = 3;

/// A checkpoint that cannot be read: what() is "checkpoint '<file>': <problem>", where problem
/// names the failure (bad magic, unsupported version, dimension mismatch, field list mismatch,
/// truncated, checksum mismatch, corrupt/absurd size, ...).
class CheckpointError : public std::runtime_error {
public:
    CheckpointError(const std::filesystem::path& file, const std::string& problem);
    const std::filesystem::path& file() const { return file_; }
    const std::string& problem() const { return problem_; }

private:
    std::filesystem::path file_;
    std::string problem_;
};

/// Scalar simulation state stored alongside the particles. `numbers` and `texts` are free-form
/// key/value lists for the caller's bookkeeping (next snapshot index, PVD entries, gauge CSV...);
/// they round-trip in order, duplicates included.
struct CheckpointState {
    double time = 0;
    double dt = 0;
    long steps = 0;
    std::vector<std::pair<std::string, double>> numbers;
    std::vector<std::pair<std::string, std::string>> texts;
};

/// Writes a checkpoint atomically (temporary file + fsync + rename, see AtomicFile.hpp); throws
/// std::runtime_error naming the path if the file cannot be written.
template <int D>
void writeCheckpoint(const std::filesystem::path& file, const Particles<D>& particles,
                     const std::vector<FlawTable>& flaws, const CheckpointState& state);

/// Reads a checkpoint written by writeCheckpoint<D>. Throws CheckpointError on any problem; the
/// outputs are only modified when the whole file has been read and verified.
template <int D>
void readCheckpoint(const std::filesystem::path& file, Particles<D>& particles,
                    std::vector<FlawTable>& flaws, CheckpointState& state);

/// Dimension recorded in a checkpoint, from its header only (magic, version, dimension, size).
/// Throws CheckpointError like readCheckpoint.
int checkpointDimension(const std::filesystem::path& file);

/// Stable field names, in Particles<D>::forEachArray order (the same for every D).
const std::vector<std::string>& checkpointFieldNames();

/// The 64-bit checksum of the format (XXH64 algorithm, seed 0). Exposed for tests and fuzzers
/// that need to build files with a valid checksum.
std::uint64_t checkpointHash64(const void* data, std::size_t size);

}  // namespace blastsph
