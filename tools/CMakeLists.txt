# The railcosim command: only tools/ parses command lines.
file(GLOB RAILCOSIM_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/railcosim/*.cpp)
if(RAILCOSIM_CLI_SOURCES)
  add_executable(railcosim ${RAILCOSIM_CLI_SOURCES})
  target_link_libraries(railcosim PRIVATE railcosim_campaigns railcosim_live CLI11::CLI11 railcosim_warnings)
  railcosim_link_statically(railcosim)  # start-up (cmake/StaticDependencies.cmake)
  # `campaign --mpi` opens librailcosim_mpi.so (campaigns/CMakeLists.txt) from this program's
  # folder; without MPI it says it was built without.
  if(TARGET railcosim_mpi)
    add_dependencies(railcosim railcosim_mpi)
    target_compile_definitions(railcosim PRIVATE RAILCOSIM_HAVE_MPI=1
      RAILCOSIM_MPI_MODULE="$<TARGET_FILE_NAME:railcosim_mpi>")
  endif()
endif()
if(RAILCOSIM_BUILD_BENCH)
  add_subdirectory(bench)
endif()
