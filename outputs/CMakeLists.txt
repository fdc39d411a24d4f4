# railcosim_outputs: a run record -> files (summary.json, CSV, report) and the run folder's
# atomic commit. Every .cpp in this folder (one concept per file).
file(GLOB RAILCOSIM_OUTPUTS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(railcosim_outputs STATIC ${RAILCOSIM_OUTPUTS_SOURCES})
target_include_directories(railcosim_outputs PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(railcosim_outputs PUBLIC railcosim_scenarios nlohmann_json::nlohmann_json PRIVATE railcosim_warnings)
