#include "outputs/matio_library.h"

#include <dlfcn.h>

#include <string>

#include "outputs/buffered_file.h"

#ifndef RAILCOSIM_MATIO_SONAME
#define RAILCOSIM_MATIO_SONAME "libmatio.so"
#endif

namespace railcosim::outputs {
namespace {

template <class F>
void resolve(void* handle, F& slot, const char* name) {
  void* symbol = dlsym(handle, name);
  if (symbol == nullptr) {
    throw WriteError(std::string("cannot write results.mat: ") + RAILCOSIM_MATIO_SONAME + " has no " + name);
  }
  slot = reinterpret_cast<F>(symbol);
}

MatioLibrary load() {
  // The library railcosim was built against (its SONAME, found by CMake): the same ABI as matio.h.
  void* handle = dlopen(RAILCOSIM_MATIO_SONAME, RTLD_NOW | RTLD_LOCAL);
  if (handle == nullptr) {
    const char* why = dlerror();
    throw WriteError(std::string("cannot write results.mat: cannot load ") + RAILCOSIM_MATIO_SONAME + ": " +
                     (why ? why : "dlopen failed"));
  }
  MatioLibrary m{};
  resolve(handle, m.LogInitFunc, "Mat_LogInitFunc");
  resolve(handle, m.CreateVer, "Mat_CreateVer");
  resolve(handle, m.Open, "Mat_Open");
  resolve(handle, m.Close, "Mat_Close");
  resolve(handle, m.VarCreate, "Mat_VarCreate");
  resolve(handle, m.VarCreateStruct2, "Mat_VarCreateStruct2");
  resolve(handle, m.VarSetStructFieldByIndex, "Mat_VarSetStructFieldByIndex");
  resolve(handle, m.VarSetCell, "Mat_VarSetCell");
  resolve(handle, m.VarWrite, "Mat_VarWrite");
  resolve(handle, m.VarReadNextInfo, "Mat_VarReadNextInfo");
  resolve(handle, m.VarFree, "Mat_VarFree");
  return m;  // the handle stays open for the process
}

}  // namespace

const MatioLibrary& matio() {
  static const MatioLibrary library = load();  // a load that threw is tried again by the next call
  return library;
}

}  // namespace railcosim::outputs
