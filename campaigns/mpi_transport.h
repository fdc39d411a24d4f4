#pragma once
// The message passing of `campaign --mpi` (campaigns/mpi_campaign.h), behind an interface. MPI
// itself (OpenMPI: libmpi and some ten libraries under it) is in a module, librailcosim_mpi.so
// (campaigns/mpi_transport_module.cpp), which the railcosim command opens with dlopen for --mpi
// only, so that no other process loads MPI at start-up. Tests drive a campaign through an
// in-process transport instead.
#include <memory>
#include <stdexcept>
#include <string>

namespace railcosim::campaigns {

// One rank's view of MPI_COMM_WORLD. Every call blocks like its MPI counterpart; MPI's errors
// end the job (MPI_ERRORS_ARE_FATAL), so none is reported here.
class MpiTransport {
 public:
  static constexpr int kAny = -1;  // receive(): MPI_ANY_SOURCE, MPI_ANY_TAG
  struct Message {
    int source = 0;
    int tag = 0;
    std::string bytes;
  };

  virtual ~MpiTransport() = default;  // the module's: MPI_Finalize
  virtual int rank() const = 0;
  virtual int size() const = 0;
  // MPI_Bcast from rank 0: on return `text` is rank 0's on every rank. Every rank calls it.
  virtual void broadcast(std::string& text) = 0;
  // MPI_Send of bytes.
  virtual void send(int destination, int tag, const std::string& bytes) = 0;
  // The next message from `source` with `tag` (either may be kAny), whatever its length
  // (MPI_Probe, then MPI_Recv of that message).
  virtual Message receive(int source, int tag) = 0;
  // MPI_Abort(MPI_COMM_WORLD, status): ends every rank of the job; does not return.
  virtual void abort(int status) = 0;
};

// dlopen could not load the module or find its factory: "cannot load PATH: WHY".
class MpiModuleError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Opens the module at `module_path` (kept open for the process) and MPI through it (MPI_Init
// with argc and argv, which MPI may change). Throws MpiModuleError.
std::unique_ptr<MpiTransport> open_mpi_transport(const std::string& module_path, int& argc, char**& argv);

// The module's one export (extern "C", so that dlsym finds it by this name): a new transport
// after MPI_Init, to be deleted (MPI_Finalize) by the caller.
inline constexpr const char* kMpiTransportFactory = "railcosim_mpi_transport_open";
using MpiTransportFactory = MpiTransport* (*)(int* argc, char*** argv);

}  // namespace railcosim::campaigns
