# railcosim_outputs: a run record -> files (summary.json, CSV, report) and the run folder's
# atomic commit. Every .cpp in this folder (one concept per file).
file(GLOB RAILCOSIM_OUTPUTS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(railcosim_outputs STATIC ${RAILCOSIM_OUTPUTS_SOURCES})
target_include_directories(railcosim_outputs PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(railcosim_outputs PUBLIC railcosim_scenarios nlohmann_json::nlohmann_json Threads::Threads
  Boost::headers PRIVATE railcosim_warnings)  # Boost: outputs/background_writer.h
# packets.pcap (libpcap) and results.mat (libmatio): Debian's libpcap-dev and libmatio-dev.
# Both are opened with dlopen when a file is written (outputs/pcap_library.h, matio_library.h),
# not linked: only their headers here, and the SONAME of each library found, the ABI of that
# header. GLOBAL: test_outputs reads .pcap and .mat files back with the libraries themselves.
find_package(PkgConfig REQUIRED)
pkg_check_modules(RAILCOSIM_PCAP REQUIRED IMPORTED_TARGET GLOBAL libpcap)
pkg_check_modules(RAILCOSIM_MATIO REQUIRED IMPORTED_TARGET GLOBAL matio)
target_include_directories(railcosim_outputs PRIVATE ${RAILCOSIM_PCAP_INCLUDE_DIRS} ${RAILCOSIM_MATIO_INCLUDE_DIRS})
target_link_libraries(railcosim_outputs PRIVATE ${CMAKE_DL_LIBS})
# rc_soname(VAR PKG LIB): the SONAME of the library LIB that pkg-config's PKG points to.
function(rc_soname var pkg lib)
  find_library(${pkg}_FILE NAMES ${lib} HINTS ${${pkg}_LIBRARY_DIRS} REQUIRED)
  execute_process(COMMAND objdump -p ${${pkg}_FILE} OUTPUT_VARIABLE _elf ERROR_QUIET)
  if(_elf MATCHES "SONAME +([^ \n]+)")
    set(${var} ${CMAKE_MATCH_1} PARENT_SCOPE)
  else()
    get_filename_component(_name ${${pkg}_FILE} NAME)
    set(${var} ${_name} PARENT_SCOPE)
  endif()
endfunction()
rc_soname(_rc_pcap_soname RAILCOSIM_PCAP pcap)
rc_soname(_rc_matio_soname RAILCOSIM_MATIO matio)
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/pcap_library.cpp PROPERTIES
  COMPILE_DEFINITIONS "RAILCOSIM_PCAP_SONAME=\"${_rc_pcap_soname}\"")
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/matio_library.cpp PROPERTIES
  COMPILE_DEFINITIONS "RAILCOSIM_MATIO_SONAME=\"${_rc_matio_soname}\"")

# outputs/version.h (railcosim_version() in summary.json): `git describe --always --dirty` at
# build time, the project version outside a git checkout.
set(_rc_version_dir ${CMAKE_CURRENT_BINARY_DIR}/generated)
add_custom_target(railcosim_version_header
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${_rc_version_dir}/outputs/version.h
          -DFALLBACK=${PROJECT_VERSION} -P ${CMAKE_CURRENT_SOURCE_DIR}/version.cmake
  BYPRODUCTS ${_rc_version_dir}/outputs/version.h
  COMMENT "railcosim version from git describe"
  VERBATIM)
add_dependencies(railcosim_outputs railcosim_version_header)
target_include_directories(railcosim_outputs PRIVATE ${_rc_version_dir})
