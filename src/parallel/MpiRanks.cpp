// MPI implementation of Ranks (core/Ranks.hpp): MPI_Allgatherv in place for the shares of a
// particle array, MPI_Allreduce for sums and agreement, MPI_Abort for an error on some ranks.
#include "parallel/MpiRanks.hpp"

#include <cstdint>
#include <cstdlib>
#include <limits>
#include <stdexcept>

#include <mpi.h>

namespace blastsph {

namespace {

class MpiRanks final : public Ranks {
public:
    MpiRanks(int& argc, char**& argv) {
        int provided = 0;
        // Only the main thread calls MPI (outside the OpenMP regions).
        MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
        MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
        MPI_Comm_size(MPI_COMM_WORLD, &size_);
    }
    ~MpiRanks() override { MPI_Finalize(); }
    int rank() const override { return rank_; }
    int size() const override { return size_; }

    void allgather(void* data, std::size_t itemBytes, const std::vector<std::size_t>& shares) const override {
        std::vector<int> counts(size_), starts(size_);
        for (int r = 0; r < size_; ++r) {
            const std::size_t begin = shares[r], count = shares[r + 1] - shares[r];
            if (begin > static_cast<std::size_t>(std::numeric_limits<int>::max()) ||
                count > static_cast<std::size_t>(std::numeric_limits<int>::max()))
                throw std::runtime_error("more particles than one MPI message can index (2^31)");
            counts[r] = static_cast<int>(count);
            starts[r] = static_cast<int>(begin);
        }
        MPI_Datatype item;
        MPI_Type_contiguous(static_cast<int>(itemBytes), MPI_BYTE, &item);
        MPI_Type_commit(&item);
        MPI_Allgatherv(MPI_IN_PLACE, 0, MPI_DATATYPE_NULL, data, counts.data(), starts.data(), item, MPI_COMM_WORLD);
        MPI_Type_free(&item);
    }
    std::vector<double> gather(double local) const override {
        std::vector<double> all(size_);
        MPI_Allgather(&local, 1, MPI_DOUBLE, all.data(), 1, MPI_DOUBLE, MPI_COMM_WORLD);
        return all;
    }
    std::size_t sum(std::size_t local) const override {
        std::uint64_t in = local, out = 0;
        MPI_Allreduce(&in, &out, 1, MPI_UINT64_T, MPI_SUM, MPI_COMM_WORLD);
        return static_cast<std::size_t>(out);
    }
    bool same(double local) const override {
        const double in[2] = {local, -local};
        double out[2] = {0, 0};
        MPI_Allreduce(in, out, 2, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
        return out[0] == local && -out[1] == local;
    }
    bool any(bool local) const override {
        int in = local ? 1 : 0, out = 0;
        MPI_Allreduce(&in, &out, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
        return out != 0;
    }
    void abort(int status) const override { MPI_Abort(MPI_COMM_WORLD, status); }

private:
    int rank_ = 0, size_ = 1;
};

/// Set by the launchers of Open MPI, MPICH/Hydra and PMIx (Slurm's srun --mpi=pmix/pmi2) in every
/// process they start.
bool launchedByMpi() {
    for (const char* var : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK"})
        if (std::getenv(var)) return true;
    return false;
}

}  // namespace

std::unique_ptr<Ranks> startMpiIfLaunched(int& argc, char**& argv) {
    if (!launchedByMpi()) return nullptr;
    return std::make_unique<MpiRanks>(argc, argv);
}

}  // namespace blastsph
