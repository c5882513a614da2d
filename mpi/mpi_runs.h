#pragma once

// The MPI side of avoidlab (docs/mpi.md): under mpirun or srun, rank 0 runs
// the command and every other rank serves it runs. Rank 0's RunExecutor
// hands out run indices in small chunks on request, computes runs itself
// on its own threads, gathers every result and delivers it to the Monte
// Carlo callbacks in run order; only rank 0 reads input, prints and writes
// files. Without an MPI launcher (or with one rank) nothing changes.

namespace avoidlab {

struct MpiWorld {
  int rank = 0;
  int size = 1;  // 1: not launched by an MPI launcher, or a single rank
};

// Initialises MPI when an MPI launcher started this process (its
// environment says so), and on rank 0 of a job of two or more ranks
// installs the executor that spreads runs across them (SetRunExecutor).
// MPI calls that fail print the call and the error, then abort the job.
MpiWorld StartMpi(int& argc, char**& argv);

// Ranks > 0: runs what rank 0 hands out until rank 0 finishes, then
// finalises MPI and returns rank 0's exit status.
int ServeRuns();

// Rank 0: tells the other ranks to exit with `status`, finalises MPI and
// returns `status`. Without MPI it only returns `status`.
int FinishMpi(int status);

}  // namespace avoidlab
