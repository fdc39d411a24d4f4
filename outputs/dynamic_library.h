#pragma once
// A shared library opened with dlopen when an output first needs it, instead of linked: libmatio
// (results.mat) and libpcap (packets.pcap) pull dozens of libraries that every railcosim process
// would otherwise load at start-up. Failures are WriteErrors (buffered_file.h) naming the output
// and the library, e.g. "cannot write packets.pcap: cannot load libpcap.so.0.8: ...".
#include <string>

namespace railcosim::outputs {

class DynamicLibrary {
 public:
  // Opens `soname` (the one railcosim was built against: the ABI of the header it compiled
  // with). The handle stays open for the process. `output` names the file in messages.
  DynamicLibrary(const char* soname, const char* output);
  // Sets `slot` to the function `name`.
  template <class F>
  void resolve(F& slot, const char* name) const {
    slot = reinterpret_cast<F>(symbol(name));
  }

 private:
  void* symbol(const char* name) const;

  void* handle_ = nullptr;
  std::string soname_;
  std::string output_;
};

}  // namespace railcosim::outputs
