# railcosim_campaigns: batch attack campaigns. Campaign files, the run plan, golden runs and
# outcome classes, execution on a thread pool (and MPI, tools/railcosim), the SQLite results
# database, statistics and the campaign report. Every .cpp in this folder (one concept per file).
file(GLOB RAILCOSIM_CAMPAIGNS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(railcosim_campaigns STATIC ${RAILCOSIM_CAMPAIGNS_SOURCES})
target_include_directories(railcosim_campaigns PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(railcosim_campaigns PUBLIC railcosim_outputs SQLite::SQLite3 Boost::headers Threads::Threads
  PRIVATE railcosim_warnings)
