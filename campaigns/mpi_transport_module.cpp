// librailcosim_mpi.so: campaigns/mpi_transport.h over MPI_COMM_WORLD, the only code that calls
// MPI. Built as a MODULE next to tools/railcosim (campaigns/CMakeLists.txt), opened with dlopen
// by `railcosim campaign --mpi` (campaigns::open_mpi_transport).
#include <mpi.h>

#include <cstdlib>
#include <type_traits>

#include "campaigns/mpi_transport.h"

namespace railcosim::campaigns {
namespace {

class MpiWorld final : public MpiTransport {
 public:
  MpiWorld(int* argc, char*** argv) {
    MPI_Init(argc, argv);
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
  }
  ~MpiWorld() override { MPI_Finalize(); }
  MpiWorld(const MpiWorld&) = delete;
  MpiWorld& operator=(const MpiWorld&) = delete;

  int rank() const override { return rank_; }
  int size() const override { return size_; }

  void broadcast(std::string& text) override {
    unsigned long long n = text.size();
    MPI_Bcast(&n, 1, MPI_UNSIGNED_LONG_LONG, 0, MPI_COMM_WORLD);
    text.resize(n);
    if (n > 0) MPI_Bcast(text.data(), static_cast<int>(n), MPI_CHAR, 0, MPI_COMM_WORLD);
  }

  void send(int destination, int tag, const std::string& bytes) override {
    // MPI_Send does not write through its buffer; older MPI headers lack the const.
    MPI_Send(const_cast<char*>(bytes.data()), static_cast<int>(bytes.size()), MPI_BYTE, destination, tag,
             MPI_COMM_WORLD);
  }

  Message receive(int source, int tag) override {
    MPI_Status st;
    MPI_Probe(source == kAny ? MPI_ANY_SOURCE : source, tag == kAny ? MPI_ANY_TAG : tag, MPI_COMM_WORLD, &st);
    int count = 0;
    MPI_Get_count(&st, MPI_BYTE, &count);
    Message m{st.MPI_SOURCE, st.MPI_TAG, std::string(static_cast<std::size_t>(count), '\0')};
    // The probed message: messages from one source with one tag are not overtaken.
    MPI_Recv(m.bytes.data(), count, MPI_BYTE, st.MPI_SOURCE, st.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    return m;
  }

  void abort(int status) override {
    MPI_Abort(MPI_COMM_WORLD, status);
    std::_Exit(status);  // MPI_Abort does not return; should it, this rank still ends
  }

 private:
  int rank_ = 0, size_ = 1;
};

}  // namespace
}  // namespace railcosim::campaigns

extern "C" __attribute__((visibility("default"))) railcosim::campaigns::MpiTransport* railcosim_mpi_transport_open(
    int* argc, char*** argv) {
  return new railcosim::campaigns::MpiWorld(argc, argv);
}
static_assert(std::is_same_v<decltype(&railcosim_mpi_transport_open), railcosim::campaigns::MpiTransportFactory>);
