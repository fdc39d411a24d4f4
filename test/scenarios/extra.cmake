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
# With platoons: the followers of every platoon, and a platoon target as one interval per radio
# (it said "3 followers" and "1 attack interval(s)", the first platoon's and the entries as written).
set(LINE_200KM ${PROJECT_SOURCE_DIR}/scenarios/what-if/line-200km-rbc-attack.yaml)
add_test(NAME cli_validate_counts_every_platoon_and_every_expanded_interval
  COMMAND ${SET_CHECK} 0 "ok (60 followers in 20 platoons, 600 s, 4 attack interval(s), 0 timeline action(s), seed 1)" -
          $<TARGET_FILE:railcosim> validate ${LINE_200KM} --set "attacks[0].target=platoon:p2")
add_test(NAME cli_run_set_changes_the_run
  COMMAND ${SET_CHECK} 0 "${SET_OUT}/short" ${SET_OUT}/short
          $<TARGET_FILE:railcosim> run ${NO_ATTACK} --set simulation.duration=2 --set outputs.record_period=1
          --no-report --out ${SET_OUT}/short)
add_test(NAME cli_params_prints_the_declared_tables
  COMMAND ${SET_CHECK} 0 "| `rho_max` | – | `0.3` | (0, 1] |" - $<TARGET_FILE:railcosim> params --markdown)
# no_chmod runs a command with mode changes failing (a seccomp filter), as some file systems do.
add_executable(no_chmod ${CMAKE_CURRENT_SOURCE_DIR}/scenarios/no_chmod/no_chmod.cpp)
target_link_libraries(no_chmod PRIVATE railcosim_warnings)
add_test(NAME cli_params_update_writes_whole_or_not_at_all_and_refuses_bad_markers
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scenarios/cli_params_update_check.sh $<TARGET_FILE:railcosim>
          ${PROJECT_SOURCE_DIR}/docs/scenarios.md ${PROJECT_BINARY_DIR}/test-cli-params-update $<TARGET_FILE:no_chmod>)
# A run folder's scenario.yaml is the scenario that ran, its seed included (it said the file's
# seed, so that rerunning it ran another one): --seed is in it, after any --set of the seed, also
# where the file gives no seed; and the rerun of a copy writes the same files.
set(SEED_RERUN bash ${CMAKE_CURRENT_SOURCE_DIR}/scenarios/cli_seed_rerun_check.sh)
add_test(NAME cli_run_seed_is_in_scenario_yaml_and_its_rerun_writes_the_same_files
  COMMAND ${SEED_RERUN} ${SET_OUT}/seed-rerun 2 $<TARGET_FILE:railcosim>
          ${PROJECT_SOURCE_DIR}/scenarios/what-if/realistic-gsmr.yaml --seed 2 --set simulation.seed=3
          --set simulation.duration=35)
add_test(NAME cli_run_seed_of_a_scenario_without_one_is_in_scenario_yaml
  COMMAND sh -c "mkdir -p ${SET_OUT} && sed '/^  seed:/d' ${NO_ATTACK} > ${SET_OUT}/no-seed.yaml && ! grep -q seed ${SET_OUT}/no-seed.yaml && bash ${CMAKE_CURRENT_SOURCE_DIR}/scenarios/cli_seed_rerun_check.sh ${SET_OUT}/seed-created 5 $<TARGET_FILE:railcosim> ${SET_OUT}/no-seed.yaml --seed 5 --set simulation.duration=3")
# --seed N is --set simulation.seed=N (given last): the file's reader, range and messages, naming
# the option. It was CLI11's own: 017 ran seed 15 (octal), 08 was "Could not convert: --seed = 08",
# and it took up to 2^64 - 1 where the file and a campaign's seeds stop at 2^63 - 1.
set(SEED_RANGE "expected an integer in [0, 9223372036854775807]")
add_test(NAME cli_run_negative_seed_exits_2_and_writes_nothing
  COMMAND ${SET_CHECK} 2 "--seed -1: error: simulation.seed = -1 is out of range; ${SEED_RANGE}"
          ${SET_OUT}/seed-negative $<TARGET_FILE:railcosim> run ${NO_ATTACK} --seed -1 --out ${SET_OUT}/seed-negative)
add_test(NAME cli_run_non_integer_seed_exits_2_and_writes_nothing
  COMMAND ${SET_CHECK} 2 "--seed 1.5: error: simulation.seed = '1.5' is not an integer; ${SEED_RANGE}"
          ${SET_OUT}/seed-fraction $<TARGET_FILE:railcosim> run ${NO_ATTACK} --seed 1.5 --out ${SET_OUT}/seed-fraction)
foreach(seed 9223372036854775808 18446744073709551615 18446744073709551616)
  add_test(NAME cli_run_seed_${seed}_past_2_63_minus_1_exits_2_and_writes_nothing
    COMMAND ${SET_CHECK} 2 "--seed ${seed}: error: simulation.seed = ${seed} is out of range; ${SEED_RANGE}"
            ${SET_OUT}/seed-${seed} $<TARGET_FILE:railcosim> run ${NO_ATTACK} --seed ${seed} --out ${SET_OUT}/seed-${seed})
endforeach()
foreach(pair 017=17 08=8 0=0 9223372036854775807=9223372036854775807)
  string(REPLACE "=" ";" pair ${pair})
  list(GET pair 0 given)
  list(GET pair 1 seed)
  add_test(NAME cli_validate_seed_${given}_is_seed_${seed}
    COMMAND ${SET_CHECK} 0 "0 timeline action(s), seed ${seed})" - $<TARGET_FILE:railcosim> validate ${NO_ATTACK} --seed ${given})
endforeach()
add_test(NAME cli_run_seed_with_leading_zeros_runs_that_decimal_seed
  COMMAND sh -c "rm -rf ${SET_OUT}/seed-017 ${SET_OUT}/set-17 && $<TARGET_FILE:railcosim> run ${PROJECT_SOURCE_DIR}/scenarios/what-if/realistic-gsmr.yaml --set simulation.duration=35 --no-report --seed 017 --out ${SET_OUT}/seed-017 > /dev/null 2>&1 && $<TARGET_FILE:railcosim> run ${PROJECT_SOURCE_DIR}/scenarios/what-if/realistic-gsmr.yaml --set simulation.duration=35 --no-report --set simulation.seed=17 --out ${SET_OUT}/set-17 > /dev/null 2>&1 && grep -qx '  \"seed\": 17,' ${SET_OUT}/seed-017/summary.json && cmp ${SET_OUT}/seed-017/packets.csv ${SET_OUT}/set-17/packets.csv")
# The run-size estimate (scenarios/run_estimate.h) against real runs of shipped scenarios
# (test/scenarios/run_size_check.sh): each file within a factor 3 of the estimate, never above the bound.
set(SIZE_CHECK bash ${CMAKE_CURRENT_SOURCE_DIR}/scenarios/run_size_check.sh 3 ${PROJECT_BINARY_DIR}/test-run-size)
foreach(name paper/no-attack paper/attack-train3 what-if/realistic-gsmr what-if/link-failure-and-gust)
  string(REPLACE "/" "_" tag ${name})
  add_test(NAME cli_run_size_estimate_matches_a_real_run_of_${tag}
    COMMAND ${SIZE_CHECK}/${tag} $<TARGET_FILE:railcosim> ${PROJECT_SOURCE_DIR}/scenarios/${name}.yaml
            --set simulation.duration=60)
endforeach()
# With the exports: packets.pcap and results.mat are estimated and checked too.
foreach(name paper/attack-train3 what-if/realistic-gsmr)
  string(REPLACE "/" "_" tag ${name})
  add_test(NAME cli_run_size_estimate_of_the_exports_matches_a_real_run_of_${tag}
    COMMAND ${SIZE_CHECK}/exports_${tag} $<TARGET_FILE:railcosim> ${PROJECT_SOURCE_DIR}/scenarios/${name}.yaml
            --set simulation.duration=60 --set outputs.pcap=true --set outputs.mat=true)
endforeach()
add_test(NAME cli_run_refuses_an_oversized_run_before_writing
  COMMAND ${SET_CHECK} 2 "error: the run is too large: its output is estimated at 762 GB (over --max-output-size 4.29 GB), most of it timeseries.csv (4e+09 rows, 760 GB)"
          ${SET_OUT}/huge $<TARGET_FILE:railcosim> run ${NO_ATTACK} --set simulation.duration=1e5
          --set simulation.sampling_period=1e-4 --set outputs.record_period=1e-4 --out ${SET_OUT}/huge)
add_test(NAME cli_run_max_output_size_accepts_a_suffix_and_refuses_a_small_budget
  COMMAND ${SET_CHECK} 2 "over --max-output-size 1.05 MB" ${SET_OUT}/budget $<TARGET_FILE:railcosim> run ${NO_ATTACK}
          --set simulation.duration=60 --max-output-size 1M --out ${SET_OUT}/budget)
add_test(NAME cli_run_max_memory_refuses_a_small_budget
  COMMAND ${SET_CHECK} 2 "its memory is estimated at 26.9 MB (over --max-memory 10.5 MB)" ${SET_OUT}/mem
          $<TARGET_FILE:railcosim> run ${NO_ATTACK} --set simulation.duration=60 --max-memory 10M --out ${SET_OUT}/mem)
add_test(NAME cli_validate_prints_the_run_size_estimate
  COMMAND ${SET_CHECK} 0 "timeseries.csv 2404 rows ~457 kB" - $<TARGET_FILE:railcosim> validate ${NO_ATTACK}
          --set simulation.duration=60)
add_test(NAME cli_validate_refuses_a_bad_size
  COMMAND ${SET_CHECK} 2 "'12Q' is not a size; expected e.g. 500M, 2G or 4294967296" - $<TARGET_FILE:railcosim> validate
          ${NO_ATTACK} --max-output-size 12Q)
# A path-valued option or argument of any subcommand (and live --external) given as '': exit 2 at
# parsing, naming the option (--figures '', --keys '' and --update '' were ignored, --out '' exit 1).
add_test(NAME cli_empty_path_values_exit_2_naming_the_option
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scenarios/cli_empty_values_check.sh $<TARGET_FILE:railcosim> ${PROJECT_SOURCE_DIR})
