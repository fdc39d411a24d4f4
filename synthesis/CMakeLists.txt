# railcosim_synthesis: LMI/SDP gain design and verification (Theorem 2, condition 31) and the
# CSDP wrapper; every .cpp in this folder (one concept per file). The closed loop (trains/)
# does not link CSDP.
file(GLOB RAILCOSIM_SYNTHESIS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(railcosim_synthesis STATIC ${RAILCOSIM_SYNTHESIS_SOURCES})
target_include_directories(railcosim_synthesis PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(railcosim_synthesis PUBLIC railcosim_trains Eigen3::Eigen railcosim::csdp Threads::Threads PRIVATE railcosim_warnings)
