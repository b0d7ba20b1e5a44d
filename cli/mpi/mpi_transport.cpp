// MpiTransport on Open MPI (mpi_transport.hpp): the module armtune_mpi.so.
#include "mpi_transport.hpp"

#include <mpi.h>

#include <chrono>
#include <climits>
#include <stdexcept>
#include <thread>

namespace armtune::cli {
namespace {

void pause(int poll_ms) {
  if (poll_ms > 0) std::this_thread::sleep_for(std::chrono::milliseconds(poll_ms));
}

class OpenMpi final : public MpiTransport {
 public:
  void init(int& rank, int& size) override {
    int provided = 0;
    MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &size);
  }

  void finalize() override { MPI_Finalize(); }

  void finalize_quietly(int poll_ms) override {
    MPI_Request req;
    MPI_Ibarrier(MPI_COMM_WORLD, &req);
    int done = 0;
    for (;;) {
      MPI_Test(&req, &done, MPI_STATUS_IGNORE);
      if (done) break;
      pause(poll_ms);
    }
    MPI_Finalize();
  }

  void abort(int code) override { MPI_Abort(MPI_COMM_WORLD, code); }

  void send(const std::string& bytes, int to, int tag) override {
    if (bytes.size() > static_cast<std::size_t>(INT_MAX)) throw std::runtime_error("--mpi: a job's files exceed 2 GiB");
    MPI_Send(bytes.data(), static_cast<int>(bytes.size()), MPI_BYTE, to, tag, MPI_COMM_WORLD);
  }

  int receive(int from, int poll_ms, std::string& bytes, int& source) override {
    MPI_Status st;
    int flag = 0;
    for (;;) {
      MPI_Iprobe(from == kAnySource ? MPI_ANY_SOURCE : from, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st);
      if (flag) break;
      pause(poll_ms);
    }
    int count = 0;
    MPI_Get_count(&st, MPI_BYTE, &count);
    bytes.assign(static_cast<std::size_t>(count), '\0');
    MPI_Recv(bytes.data(), count, MPI_BYTE, st.MPI_SOURCE, st.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    source = st.MPI_SOURCE;
    return st.MPI_TAG;
  }

  void gather(const char* word, int width, char* all) override {
    MPI_Gather(word, width, MPI_CHAR, all, width, MPI_CHAR, 0, MPI_COMM_WORLD);
  }

  void broadcast(std::string& bytes) override {
    unsigned long long n = bytes.size();
    MPI_Bcast(&n, 1, MPI_UNSIGNED_LONG_LONG, 0, MPI_COMM_WORLD);
    bytes.resize(n);
    MPI_Bcast(bytes.data(), static_cast<int>(n), MPI_CHAR, 0, MPI_COMM_WORLD);
  }
};

}  // namespace
}  // namespace armtune::cli

extern "C" armtune::cli::MpiTransport* armtune_mpi_transport() {
  static armtune::cli::OpenMpi transport;
  return &transport;
}
