#include "campaigns/mpi_transport.h"

#include <dlfcn.h>

namespace railcosim::campaigns {

std::unique_ptr<MpiTransport> open_mpi_transport(const std::string& module_path, int& argc, char**& argv) {
  // RTLD_GLOBAL (the module and libmpi, libopen-rte, libopen-pal under it): OpenMPI 4 dlopens
  // its MCA components during MPI_Init, and some use libmpi's symbols without naming libmpi as a
  // dependency (Debian's mca_pml_ob1.so: 67 undefined ompi/opal/mca symbols, no libmpi NEEDED),
  // so they find them only in the global scope. With RTLD_LOCAL, Debian's 4.1.4 happened to work
  // because an earlier component that does need libmpi promoted it; not something to rely on.
  void* handle = dlopen(module_path.c_str(), RTLD_NOW | RTLD_GLOBAL);
  if (handle == nullptr) {
    const char* why = dlerror();
    throw MpiModuleError("cannot load " + module_path + ": " + (why ? why : "dlopen failed"));
  }
  void* symbol = dlsym(handle, kMpiTransportFactory);
  if (symbol == nullptr) {
    const char* why = dlerror();
    throw MpiModuleError("cannot load " + module_path + ": " + (why ? why : kMpiTransportFactory));
  }
  // Never dlclosed: MPI keeps hooks (atexit, its progress threads) in the libraries.
  return std::unique_ptr<MpiTransport>(reinterpret_cast<MpiTransportFactory>(symbol)(&argc, &argv));
}

}  // namespace railcosim::campaigns
