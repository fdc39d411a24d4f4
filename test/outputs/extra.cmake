# test_outputs extras: the railcosim command end to end (exit codes, run + report) and, when Debian's
# chromium is installed, a headless-browser check of the report (tools/check-report.sh).
if(TARGET railcosim)
  set(_rc_out ${PROJECT_BINARY_DIR}/test-outputs-cli)
  add_test(NAME cli_run_writes_results_and_report
    COMMAND sh -c "$<TARGET_FILE:railcosim> run ${PROJECT_SOURCE_DIR}/scenarios/paper/attack-train3.yaml --out ${_rc_out}/attack-train3 --force | grep -q 'report:  ${_rc_out}/attack-train3/report.html' && test -f ${_rc_out}/attack-train3/summary.json")
  add_test(NAME cli_existing_output_exits_3
    COMMAND sh -c "mkdir -p ${_rc_out}/exists; $<TARGET_FILE:railcosim> run ${PROJECT_SOURCE_DIR}/scenarios/paper/no-attack.yaml --out ${_rc_out}/exists; test $? -eq 3")
  add_test(NAME cli_invalid_scenario_exits_2_and_writes_nothing
    COMMAND sh -c "printf 'simulation:\\n  duration: 10\\n  duration: 20\\n' > ${_rc_out}-dup.yaml; $<TARGET_FILE:railcosim> run ${_rc_out}-dup.yaml --out ${_rc_out}/dup 2> ${_rc_out}-dup.err; test $? -eq 2 && test ! -e ${_rc_out}/dup && grep -q '^${_rc_out}-dup.yaml:3:3: error: duplicate key' ${_rc_out}-dup.err")
  set_tests_properties(cli_existing_output_exits_3 PROPERTIES DEPENDS cli_run_writes_results_and_report)
  find_program(RAILCOSIM_CHROMIUM NAMES chromium chromium-browser)
  if(RAILCOSIM_CHROMIUM)
    add_test(NAME report_renders_in_headless_chromium
      COMMAND ${PROJECT_SOURCE_DIR}/tools/check-report.sh ${_rc_out}/attack-train3/report.html)
    set_tests_properties(report_renders_in_headless_chromium PROPERTIES DEPENDS cli_run_writes_results_and_report TIMEOUT 300)
  endif()
endif()
