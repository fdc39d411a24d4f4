# The railcosim command: only tools/ parses command lines.
file(GLOB RAILCOSIM_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/railcosim/*.cpp)
if(RAILCOSIM_CLI_SOURCES)
  add_executable(railcosim ${RAILCOSIM_CLI_SOURCES})
  target_link_libraries(railcosim PRIVATE railcosim_outputs CLI11::CLI11 railcosim_warnings)
endif()
if(RAILCOSIM_BUILD_BENCH)
  add_subdirectory(bench)
endif()
