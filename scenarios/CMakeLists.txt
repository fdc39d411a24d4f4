# railcosim_scenarios: the scenario language (strict YAML, typed config) and building one run.
# Every .cpp in this folder (one concept per file); the YAML scenarios live in paper/, what-if/.
file(GLOB RAILCOSIM_SCENARIOS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(railcosim_scenarios STATIC ${RAILCOSIM_SCENARIOS_SOURCES})
target_include_directories(railcosim_scenarios PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(railcosim_scenarios PUBLIC railcosim_synthesis railcosim::yaml_cpp railcosim::crypto PRIVATE railcosim_warnings)
