# railcosim_live: the live co-simulation over real UDP sockets (docs/live.md). Boost.Asio is its
# only networking library; OpenSSL gives HMAC-SHA256 and the key generator. Every .cpp here.
file(GLOB RAILCOSIM_LIVE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(railcosim_live STATIC ${RAILCOSIM_LIVE_SOURCES})
target_include_directories(railcosim_live PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(railcosim_live PUBLIC railcosim_outputs Boost::headers railcosim::crypto Threads::Threads
  PRIVATE railcosim_warnings)
