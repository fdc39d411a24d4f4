# Third-party libraries as targets that a program can take static (issue 12, point 3).
#
# The railcosim command loaded 13 shared libraries (CSDP, LAPACK, BLAS, gfortran, quadmath,
# yaml-cpp, OpenSSL's libcrypto, SQLite, libstdc++, ...): the dynamic loader's ~9 000 symbol
# lookups took ~2.7 ms of every run (`railcosim --version`: 5.0 ms against 2.3 ms linked
# statically, medians of 40 alternated runs), 5 % of the paper case's whole process. Debian ships
# the static archives in the same -dev packages (libgfortran.a: libgfortran-12-dev).
#
# Every library links railcosim::yaml_cpp, railcosim::crypto, railcosim::sqlite and
# railcosim::csdp instead of the packages' targets. Each is the shared library, or, for a program
# whose property RAILCOSIM_STATIC_DEPENDENCIES is true (railcosim_link_statically below), the
# static archives: the choice is the linked program's, so that the test and benchmark programs
# stay small. If an archive is missing, everything stays shared (with a message).
option(RAILCOSIM_STATIC_COMMAND "Link the railcosim command with static archives of its libraries" ON)

set(RAILCOSIM_STATIC_MISSING "")
macro(railcosim_find_archive var name)
  find_library(${var} NAMES ${name} ${ARGN})
  if(NOT ${var})
    list(APPEND RAILCOSIM_STATIC_MISSING ${name})
  endif()
endmacro()
# The compiler's own archives: -print-file-name prints the bare name when there is none.
macro(railcosim_find_compiler_archive var name)
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=${name} OUTPUT_VARIABLE ${var}
                  OUTPUT_STRIP_TRAILING_WHITESPACE)
  if(NOT IS_ABSOLUTE "${${var}}" OR NOT EXISTS "${${var}}")
    list(APPEND RAILCOSIM_STATIC_MISSING ${name})
  endif()
endmacro()

set(RAILCOSIM_STATIC_USABLE OFF)
if(RAILCOSIM_STATIC_COMMAND AND NOT RAILCOSIM_SANITIZE AND NOT RAILCOSIM_FUZZ)
  railcosim_find_archive(RAILCOSIM_A_YAML_CPP libyaml-cpp.a)
  railcosim_find_archive(RAILCOSIM_A_CRYPTO libcrypto.a)
  railcosim_find_archive(RAILCOSIM_A_SDP libsdp.a)
  # The reference LAPACK and BLAS of liblapack-dev and libblas-dev, not the archives the
  # alternatives system links at /usr/lib/<arch>/lib{blas,lapack}.a: an OpenBLAS alternative
  # there would change the gains' verification margins from machine to machine (and its OpenMP
  # flavour needs libgomp).
  railcosim_find_archive(RAILCOSIM_A_LAPACK liblapack.a PATHS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/lapack NO_DEFAULT_PATH)
  railcosim_find_archive(RAILCOSIM_A_BLAS libblas.a PATHS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/blas NO_DEFAULT_PATH)
  railcosim_find_compiler_archive(RAILCOSIM_A_GFORTRAN libgfortran.a)
  railcosim_find_compiler_archive(RAILCOSIM_A_QUADMATH libquadmath.a)
  railcosim_find_compiler_archive(RAILCOSIM_A_STDCXX libstdc++.a)
  railcosim_find_archive(RAILCOSIM_A_SQLITE libsqlite3.a)
  if(RAILCOSIM_STATIC_MISSING)
    message(STATUS "railcosim command: linked with shared libraries (no ${RAILCOSIM_STATIC_MISSING}; "
                   "start-up takes ~3 ms more)")
  else()
    set(RAILCOSIM_STATIC_USABLE ON)
  endif()
endif()

# railcosim_dependency(NAME SHARED... STATIC ARCHIVES...)
function(railcosim_dependency name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "" "SHARED;STATIC")
  add_library(railcosim_dep_${name} INTERFACE)
  add_library(railcosim::${name} ALIAS railcosim_dep_${name})
  if(RAILCOSIM_STATIC_USABLE)
    set(static "$<BOOL:$<TARGET_PROPERTY:RAILCOSIM_STATIC_DEPENDENCIES>>")
    target_link_libraries(railcosim_dep_${name} INTERFACE "$<${static}:${arg_STATIC}>"
                          "$<$<NOT:${static}>:${arg_SHARED}>")
  else()
    target_link_libraries(railcosim_dep_${name} INTERFACE ${arg_SHARED})
  endif()
  # The package target's headers either way.
  list(GET arg_SHARED 0 package)
  target_include_directories(railcosim_dep_${name} INTERFACE
                             $<TARGET_PROPERTY:${package},INTERFACE_INCLUDE_DIRECTORIES>)
endfunction()

railcosim_dependency(yaml_cpp SHARED yaml-cpp STATIC ${RAILCOSIM_A_YAML_CPP})
railcosim_dependency(crypto SHARED OpenSSL::Crypto STATIC ${RAILCOSIM_A_CRYPTO} ${CMAKE_DL_LIBS} Threads::Threads)
railcosim_dependency(csdp SHARED csdp::csdp
  STATIC ${RAILCOSIM_A_SDP} ${RAILCOSIM_A_LAPACK} ${RAILCOSIM_A_BLAS} ${RAILCOSIM_A_GFORTRAN} ${RAILCOSIM_A_QUADMATH} m)
# CSDP's header and definitions either way.
target_include_directories(railcosim_dep_csdp INTERFACE ${CSDP_INCLUDE_DIR})
target_compile_definitions(railcosim_dep_csdp INTERFACE NOSHORTS BIT64)
if(NOT RAILCOSIM_FUZZ)
  railcosim_dependency(sqlite SHARED SQLite::SQLite3 STATIC ${RAILCOSIM_A_SQLITE} m ${CMAKE_DL_LIBS} Threads::Threads)
endif()

# A program linked with the static archives, libstdc++ and libgcc included (the shared CSDP and
# yaml-cpp would load libstdc++.so anyway). What it still opens with dlopen brings shared copies
# along: `campaign --mpi`'s librailcosim_mpi.so (libstdc++.so under libmpi_cxx; the strings that
# cross are allocated and freed through the same malloc, and no exception crosses: MPI errors are
# fatal) and results.mat's libmatio (libcrypto.so.3 under HDF5 and curl, used by them only).
function(railcosim_link_statically target)
  if(RAILCOSIM_STATIC_USABLE)
    set_target_properties(${target} PROPERTIES RAILCOSIM_STATIC_DEPENDENCIES ON)
    target_link_options(${target} PRIVATE -static-libstdc++ -static-libgcc)
  endif()
endfunction()
