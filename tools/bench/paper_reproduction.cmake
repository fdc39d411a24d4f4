# paper_reproduction: runs the section 4 scenarios of the paper on the Fleet and prints the
# figures of docs/paper-reproduction.md as a Markdown table (owned by the trains engineer;
# included from tools/bench/CMakeLists.txt). Run: build/<dir>/tools/bench/paper_reproduction
add_executable(paper_reproduction ${CMAKE_CURRENT_SOURCE_DIR}/paper_reproduction.cpp)
target_link_libraries(paper_reproduction PRIVATE railcosim_synthesis railcosim_warnings)
