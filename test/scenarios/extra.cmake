# CLI checks of `railcosim run/validate --set` and `railcosim params` (test/scenarios/cli_set_check.sh).
set(SET_CHECK bash ${CMAKE_CURRENT_SOURCE_DIR}/scenarios/cli_set_check.sh)
set(NO_ATTACK ${PROJECT_SOURCE_DIR}/scenarios/paper/no-attack.yaml)
set(ATTACK3 ${PROJECT_SOURCE_DIR}/scenarios/paper/attack-train3.yaml)
set(SET_OUT ${PROJECT_BINARY_DIR}/test-cli-set)
add_test(NAME cli_run_set_with_an_unknown_key_exits_2_writes_nothing_and_names_the_argument
  COMMAND ${SET_CHECK} 2 "--set 'amets.rho_maxx=1': error: unknown key 'rho_maxx' in amets; did you mean 'rho_max'?"
          ${SET_OUT}/unknown $<TARGET_FILE:railcosim> run ${NO_ATTACK} --set amets.rho_maxx=1 --out ${SET_OUT}/unknown)
add_test(NAME cli_run_set_with_a_bad_value_exits_2_and_writes_nothing
  COMMAND ${SET_CHECK} 2 "--set 'amets.rho_max=2': error: amets.rho_max = 2 is out of range; expected a number in (0, 1]"
          ${SET_OUT}/range $<TARGET_FILE:railcosim> run ${NO_ATTACK} --set amets.rho_max=2 --out ${SET_OUT}/range)
add_test(NAME cli_run_set_with_an_index_past_the_end_exits_2_and_writes_nothing
  COMMAND ${SET_CHECK} 2 "--set 'attacks[1].end=40': error: attacks[1] does not exist (attacks has 1 entries)"
          ${SET_OUT}/index $<TARGET_FILE:railcosim> run ${ATTACK3} --set attacks[1].end=40 --out ${SET_OUT}/index)
add_test(NAME cli_validate_accepts_repeated_sets
  COMMAND ${SET_CHECK} 0 "ok (3 followers, 5000 s, 1 attack interval(s)" -
          $<TARGET_FILE:railcosim> validate ${ATTACK3} --set simulation.duration=5000 --set attacks[0].end=40
          --set trains.followers[2].velocity=60 --set network.model=gsmr --set network.preset=ideal)
add_test(NAME cli_run_set_changes_the_run
  COMMAND ${SET_CHECK} 0 "${SET_OUT}/short" ${SET_OUT}/short
          $<TARGET_FILE:railcosim> run ${NO_ATTACK} --set simulation.duration=2 --set outputs.record_period=1
          --no-report --out ${SET_OUT}/short)
add_test(NAME cli_params_prints_the_declared_tables
  COMMAND ${SET_CHECK} 0 "| `rho_max` | – | `0.3` | (0, 1] |" - $<TARGET_FILE:railcosim> params --markdown)
# --seed takes a whole number in [0, 2^64 - 1]: -1 wrapped to 2^64 - 1 before (issue 10).
add_test(NAME cli_run_negative_seed_exits_2_and_writes_nothing
  COMMAND ${SET_CHECK} 2 "--seed: -1 is not a seed; expected a whole number in [0, 18446744073709551615]"
          ${SET_OUT}/seed-negative $<TARGET_FILE:railcosim> run ${NO_ATTACK} --seed -1 --out ${SET_OUT}/seed-negative)
add_test(NAME cli_run_non_integer_seed_exits_2_and_writes_nothing
  COMMAND ${SET_CHECK} 2 "--seed: 1.5 is not a seed; expected a whole number in [0, 18446744073709551615]"
          ${SET_OUT}/seed-fraction $<TARGET_FILE:railcosim> run ${NO_ATTACK} --seed 1.5 --out ${SET_OUT}/seed-fraction)
