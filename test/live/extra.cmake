# test_live extras: the railcosim command itself (live_cli_test.cpp: options, signals, folders).
if(TARGET railcosim)
  target_compile_definitions(test_live PRIVATE RAILCOSIM_CLI="$<TARGET_FILE:railcosim>")
  add_dependencies(test_live railcosim)
endif()
