# railcosim_outputs: a run record -> files (summary.json, CSV, report) and the run folder's
# atomic commit. Every .cpp in this folder (one concept per file).
file(GLOB RAILCOSIM_OUTPUTS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(railcosim_outputs STATIC ${RAILCOSIM_OUTPUTS_SOURCES})
target_include_directories(railcosim_outputs PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(railcosim_outputs PUBLIC railcosim_scenarios nlohmann_json::nlohmann_json Threads::Threads PRIVATE railcosim_warnings)
# packets.pcap (libpcap) and results.mat (libmatio): Debian's libpcap-dev and libmatio-dev.
find_package(PkgConfig REQUIRED)
pkg_check_modules(RAILCOSIM_PCAP REQUIRED IMPORTED_TARGET libpcap)
# GLOBAL: test_outputs reads .mat files back with matio itself.
pkg_check_modules(RAILCOSIM_MATIO REQUIRED IMPORTED_TARGET GLOBAL matio)
target_link_libraries(railcosim_outputs PUBLIC PkgConfig::RAILCOSIM_PCAP)
# libmatio is opened with dlopen when a .mat file is written (outputs/matio_library.h), not linked:
# only its header here, and the SONAME of the library found, the ABI of that header.
target_include_directories(railcosim_outputs PRIVATE ${RAILCOSIM_MATIO_INCLUDE_DIRS})
target_link_libraries(railcosim_outputs PRIVATE ${CMAKE_DL_LIBS})
find_library(RAILCOSIM_MATIO_FILE NAMES matio HINTS ${RAILCOSIM_MATIO_LIBRARY_DIRS} REQUIRED)
execute_process(COMMAND objdump -p ${RAILCOSIM_MATIO_FILE} OUTPUT_VARIABLE _rc_matio_elf ERROR_QUIET)
if(_rc_matio_elf MATCHES "SONAME +([^ \n]+)")
  set(_rc_matio_soname ${CMAKE_MATCH_1})
else()
  get_filename_component(_rc_matio_soname ${RAILCOSIM_MATIO_FILE} NAME)
endif()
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
