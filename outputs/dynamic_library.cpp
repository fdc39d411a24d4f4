#include "outputs/dynamic_library.h"

#include <dlfcn.h>

#include "outputs/buffered_file.h"

namespace railcosim::outputs {

DynamicLibrary::DynamicLibrary(const char* soname, const char* output) : soname_(soname), output_(output) {
  handle_ = dlopen(soname, RTLD_NOW | RTLD_LOCAL);
  if (handle_ == nullptr) {
    const char* why = dlerror();
    throw WriteError("cannot write " + output_ + ": cannot load " + soname_ + ": " + (why ? why : "dlopen failed"));
  }
}

void* DynamicLibrary::symbol(const char* name) const {
  void* symbol = dlsym(handle_, name);
  if (symbol == nullptr) throw WriteError("cannot write " + output_ + ": " + soname_ + " has no " + name);
  return symbol;
}

}  // namespace railcosim::outputs
