# The campaign commands end to end (tools/railcosim): exit statuses, resume, merge of shards, and
# mpirun -np 2 --mpi against -j 1. Included from extra.cmake.
if(TARGET railcosim)
  add_test(NAME cli_campaign_commands
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/campaigns/cli_campaign.sh $<TARGET_FILE:railcosim> ${PROJECT_SOURCE_DIR})
  set_tests_properties(cli_campaign_commands PROPERTIES TIMEOUT 900)
endif()
