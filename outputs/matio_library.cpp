#include "outputs/matio_library.h"

#include "outputs/dynamic_library.h"

#ifndef RAILCOSIM_MATIO_SONAME
#define RAILCOSIM_MATIO_SONAME "libmatio.so"
#endif

namespace railcosim::outputs {
namespace {

MatioLibrary load() {
  const DynamicLibrary library(RAILCOSIM_MATIO_SONAME, "results.mat");
  MatioLibrary m{};
  library.resolve(m.LogInitFunc, "Mat_LogInitFunc");
  library.resolve(m.CreateVer, "Mat_CreateVer");
  library.resolve(m.Open, "Mat_Open");
  library.resolve(m.Close, "Mat_Close");
  library.resolve(m.VarCreate, "Mat_VarCreate");
  library.resolve(m.VarCreateStruct2, "Mat_VarCreateStruct2");
  library.resolve(m.VarSetStructFieldByIndex, "Mat_VarSetStructFieldByIndex");
  library.resolve(m.VarSetCell, "Mat_VarSetCell");
  library.resolve(m.VarWrite, "Mat_VarWrite");
  library.resolve(m.VarReadNext, "Mat_VarReadNext");
  library.resolve(m.VarFree, "Mat_VarFree");
  return m;
}

}  // namespace

const MatioLibrary& matio() {
  static const MatioLibrary library = load();  // a load that threw is tried again by the next call
  return library;
}

}  // namespace railcosim::outputs
