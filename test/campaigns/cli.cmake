# The campaign commands end to end (tools/railcosim): exit statuses, resume, merge of shards, and
# mpirun -np 2 --mpi against -j 1. Included from extra.cmake.
if(TARGET railcosim)
  add_test(NAME cli_campaign_commands
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/campaigns/cli_campaign.sh $<TARGET_FILE:railcosim> ${PROJECT_SOURCE_DIR}
                   $<IF:$<TARGET_EXISTS:railcosim_mpi>,1,0>)
  set_tests_properties(cli_campaign_commands PROPERTIES TIMEOUT 900)
  # The paper reproduction campaign (tools/paper-reproduction.sh, docs/paper-reproduction.md) stays
  # valid against the paper scenarios: a dry run accepts it, plans its 14 runs and writes nothing.
  set(_rc_repro ${PROJECT_BINARY_DIR}/test-campaign-paper-reproduction-dry-run)
  add_test(NAME cli_campaign_paper_reproduction_dry_run_plans_14_runs
    COMMAND sh -c "rm -rf ${_rc_repro} && $<TARGET_FILE:railcosim> campaign ${PROJECT_SOURCE_DIR}/scenarios/campaigns/paper-reproduction.yaml --out ${_rc_repro} --dry-run > ${_rc_repro}.out 2>&1; s=$?; cat ${_rc_repro}.out; test $s -eq 0 && grep -q 'paper-reproduction.yaml: ok (14 point(s), 14 run(s);' ${_rc_repro}.out && test ! -e ${_rc_repro}")
endif()
