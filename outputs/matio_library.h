#pragma once
// libmatio (results.mat), opened with dlopen on first use instead of linked: through HDF5 it pulls
// some 30 shared libraries (curl, TLS, Kerberos, LDAP, ...) that every railcosim process would
// otherwise load and relocate at start-up (~15 ms, more than a tenth of the paper case's run),
// while only runs with outputs.mat write a .mat file.
#include <matio.h>

namespace railcosim::outputs {

// The matio functions mat_writer.cpp calls, resolved from the library.
struct MatioLibrary {
  decltype(&Mat_LogInitFunc) LogInitFunc;
  decltype(&Mat_CreateVer) CreateVer;
  decltype(&Mat_Open) Open;
  decltype(&Mat_Close) Close;
  decltype(&Mat_VarCreate) VarCreate;
  decltype(&Mat_VarCreateStruct2) VarCreateStruct2;
  decltype(&Mat_VarSetStructFieldByIndex) VarSetStructFieldByIndex;
  decltype(&Mat_VarSetCell) VarSetCell;
  decltype(&Mat_VarWrite) VarWrite;
  decltype(&Mat_VarReadNext) VarReadNext;
  decltype(&Mat_VarFree) VarFree;
};

// Loaded once per process (thread-safe). Throws WriteError (buffered_file.h) naming the library
// if it or one of the functions cannot be found.
const MatioLibrary& matio();

}  // namespace railcosim::outputs
