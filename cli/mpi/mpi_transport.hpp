// The MPI calls of `--mpi` (job_list_mpi.cpp), behind an interface the armtune binary does not
// link: they live in the module armtune_mpi.so (mpi_transport.cpp, the only code that includes
// mpi.h), which the binary opens with dlopen only when a command is given --mpi. A run without
// --mpi then does not load Open MPI's dozen shared libraries (about 6 ms of every process on the
// machine of docs/benchmarks.md). Plain data only crosses the interface.
#pragma once

#include <string>

namespace armtune::cli {

class MpiTransport {
 public:
  static constexpr int kAnySource = -1;

  virtual ~MpiTransport() = default;
  // MPI_Init_thread (MPI_THREAD_FUNNELED): this rank and the number of ranks.
  virtual void init(int& rank, int& size) = 0;
  virtual void finalize() = 0;
  // Leaves MPI without spinning in MPI_Finalize while other ranks still work: a barrier polled
  // every `poll_ms` milliseconds, then MPI_Finalize.
  virtual void finalize_quietly(int poll_ms) = 0;
  // MPI_Abort of every rank.
  virtual void abort(int code) = 0;
  // `bytes` to rank `to` with `tag`; throws std::runtime_error beyond 2 GiB.
  virtual void send(const std::string& bytes, int to, int tag) = 0;
  // The next message from `from` (kAnySource: anyone), sleeping poll_ms between probes (0: spin);
  // returns its tag and fills `bytes` and `source`.
  virtual int receive(int from, int poll_ms, std::string& bytes, int& source) = 0;
  // Rank 0 gets every rank's `width` bytes of `word` in `all` (size × width bytes, rank 0 only).
  virtual void gather(const char* word, int width, char* all) = 0;
  // Rank 0's `bytes` on every rank.
  virtual void broadcast(std::string& bytes) = 0;
};

}  // namespace armtune::cli

// The module's one entry point (dlsym name "armtune_mpi_transport"): the transport, which lives
// as long as the process.
extern "C" armtune::cli::MpiTransport* armtune_mpi_transport();
