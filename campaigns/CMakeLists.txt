# railcosim_campaigns: batch attack campaigns. Campaign files, the run plan, golden runs and
# outcome classes, execution on a thread pool, the SQLite results database, statistics and the
# campaign report, the MPI campaign over campaigns/mpi_transport.h. Every .cpp in this folder
# (one concept per file) but mpi_transport_module.cpp, which is librailcosim_mpi.so.
file(GLOB RAILCOSIM_CAMPAIGNS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM RAILCOSIM_CAMPAIGNS_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/mpi_transport_module.cpp)
add_library(railcosim_campaigns STATIC ${RAILCOSIM_CAMPAIGNS_SOURCES})
target_include_directories(railcosim_campaigns PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(railcosim_campaigns PUBLIC railcosim_outputs railcosim::sqlite Boost::headers Threads::Threads
  PRIVATE railcosim_warnings ${CMAKE_DL_LIBS})

# librailcosim_mpi.so, when CMake finds MPI (Debian's OpenMPI): the one file that calls MPI, a
# MODULE that `railcosim campaign --mpi` dlopens from the folder of the running executable, so
# that no other railcosim process loads libmpi and the ten libraries under it. Hence its output
# goes next to tools/railcosim.
if(MPI_CXX_FOUND)
  add_library(railcosim_mpi MODULE mpi_transport_module.cpp)
  target_include_directories(railcosim_mpi PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(railcosim_mpi PRIVATE MPI::MPI_CXX railcosim_warnings)
  set_target_properties(railcosim_mpi PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tools
    CXX_VISIBILITY_PRESET hidden)
endif()
