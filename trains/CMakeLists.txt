# railcosim_trains: every .cpp in this folder (one concept per file).
file(GLOB RAILCOSIM_TRAINS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(railcosim_trains STATIC ${RAILCOSIM_TRAINS_SOURCES} ${PROJECT_SOURCE_DIR}/core/empty.cpp)
target_include_directories(railcosim_trains PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(railcosim_trains PUBLIC railcosim_net Eigen3::Eigen Threads::Threads PRIVATE railcosim_warnings)
