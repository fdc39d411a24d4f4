#include "outputs/pcap_library.h"

#include <dlfcn.h>

#include <string>

#include "outputs/buffered_file.h"

#ifndef RAILCOSIM_PCAP_SONAME
#define RAILCOSIM_PCAP_SONAME "libpcap.so"
#endif

namespace railcosim::outputs {
namespace {

template <class F>
void resolve(void* handle, F& slot, const char* name) {
  void* symbol = dlsym(handle, name);
  if (symbol == nullptr) {
    throw WriteError(std::string("cannot write packets.pcap: ") + RAILCOSIM_PCAP_SONAME + " has no " + name);
  }
  slot = reinterpret_cast<F>(symbol);
}

PcapLibrary load() {
  // The library railcosim was built against (its SONAME, found by CMake): the same ABI as pcap.h.
  void* handle = dlopen(RAILCOSIM_PCAP_SONAME, RTLD_NOW | RTLD_LOCAL);
  if (handle == nullptr) {
    const char* why = dlerror();
    throw WriteError(std::string("cannot write packets.pcap: cannot load ") + RAILCOSIM_PCAP_SONAME + ": " +
                     (why ? why : "dlopen failed"));
  }
  PcapLibrary p{};
  resolve(handle, p.open_dead_with_tstamp_precision, "pcap_open_dead_with_tstamp_precision");
  resolve(handle, p.close, "pcap_close");
  resolve(handle, p.geterr, "pcap_geterr");
  resolve(handle, p.dump_fopen, "pcap_dump_fopen");
  resolve(handle, p.dump, "pcap_dump");
  resolve(handle, p.dump_flush, "pcap_dump_flush");
  resolve(handle, p.dump_close, "pcap_dump_close");
  return p;  // the handle stays open for the process
}

}  // namespace

const PcapLibrary& libpcap() {
  static const PcapLibrary library = load();  // a load that threw is tried again by the next call
  return library;
}

}  // namespace railcosim::outputs
