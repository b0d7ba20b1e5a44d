// The MPI driver of a job list (job_list.hpp), built only with ARMTUNE_MPI.
//
// Rank 0 opens the folder (shared), checks that every rank computed the same settings fingerprint (each
// rank loads the config from its own disk: the configs must be at the same paths everywhere,
// the outputs need not be), lists the unfinished jobs and hands them out one at a time to ranks
// 1…P−1 as they ask (dynamic: a slow run does not hold up the others). A worker runs its job
// with the configured threads and sends its files back; rank 0 commits them (commit_job) and
// holds the job's lock meanwhile, so shards and plain runs can share the folder. Rank 0 only
// coordinates: it sleeps between messages instead of spinning, so it costs no core. With one
// rank, the job list runs on it like a plain run.
//
// A worker that dies takes the whole job down (Open MPI's mpirun ends every rank when one exits
// abnormally); rank 0 catches the SIGTERM that mpirun sends and prints, before exiting, which
// jobs were not committed. Every committed job is complete on disk, so the same command run
// again (with or without --mpi, or as shards) runs only the missing ones.
//
// Test hook: with ARMTUNE_TEST_MPI_ABORT_RANK=r in the environment, rank r (r >= 1) aborts
// right after computing its first job, before sending it (tests/test_cli_mpi.cpp).
#pragma once

#include <optional>

#include "../job_list.hpp"

namespace armtune::cli {

// As run_job_list (job_list.hpp) for d.mpi: initialises and finalises MPI itself.
JobListOutcome run_job_list_mpi(const JobList& jobs, const JobFolder& folder);

}  // namespace armtune::cli
