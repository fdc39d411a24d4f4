# railcosim_outputs: a run record -> files (summary.json, CSV, report) and the run folder's
# atomic commit. Every .cpp in this folder (one concept per file).
file(GLOB RAILCOSIM_OUTPUTS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(railcosim_outputs STATIC ${RAILCOSIM_OUTPUTS_SOURCES})
target_include_directories(railcosim_outputs PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(railcosim_outputs PUBLIC railcosim_scenarios nlohmann_json::nlohmann_json Threads::Threads PRIVATE railcosim_warnings)
# packets.pcap (libpcap) and results.mat (libmatio): Debian's libpcap-dev and libmatio-dev.
find_package(PkgConfig REQUIRED)
pkg_check_modules(RAILCOSIM_PCAP REQUIRED IMPORTED_TARGET libpcap)
pkg_check_modules(RAILCOSIM_MATIO REQUIRED IMPORTED_TARGET matio)
target_link_libraries(railcosim_outputs PUBLIC PkgConfig::RAILCOSIM_PCAP PkgConfig::RAILCOSIM_MATIO)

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
