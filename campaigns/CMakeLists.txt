# railcosim_campaigns: batch attack campaigns. Campaign files, the run plan, golden runs and
# outcome classes, execution on a thread pool, the SQLite results database, statistics and the
# campaign report. Every .cpp in this folder (one concept per file) but mpi_campaign.cpp, which
# is railcosim_campaigns_mpi, built when CMake finds MPI (Debian's OpenMPI).
file(GLOB RAILCOSIM_CAMPAIGNS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM RAILCOSIM_CAMPAIGNS_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/mpi_campaign.cpp)
add_library(railcosim_campaigns STATIC ${RAILCOSIM_CAMPAIGNS_SOURCES})
target_include_directories(railcosim_campaigns PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(railcosim_campaigns PUBLIC railcosim_outputs SQLite::SQLite3 Boost::headers Threads::Threads
  PRIVATE railcosim_warnings)

if(MPI_CXX_FOUND)
  add_library(railcosim_campaigns_mpi STATIC mpi_campaign.cpp)
  target_link_libraries(railcosim_campaigns_mpi PUBLIC railcosim_campaigns MPI::MPI_CXX PRIVATE railcosim_warnings)
  target_compile_definitions(railcosim_campaigns_mpi INTERFACE RAILCOSIM_HAVE_MPI=1)
endif()
