# Every program answers every kind of bad input with exit code 2 and a message naming it, before
# any run starts (README, "Exit codes").
# The patterns are extended regular expressions (tests/support/expect_exit.sh).
set(expect_2 ${PROJECT_SOURCE_DIR}/tests/support/expect_exit.sh)
set(out ${CMAKE_CURRENT_BINARY_DIR}/bad_input_out)
set(host $<TARGET_FILE:engrais-host>)
set(sim $<TARGET_FILE:engrais-sim>)
set(bench $<TARGET_FILE:engrais-bench>)
set(demo ${PROJECT_SOURCE_DIR}/launch_cfg/demo.yaml)
set(here ${CMAKE_CURRENT_SOURCE_DIR})

function(engrais_expect_2 name pattern)
  add_test(NAME bad_input_${name} COMMAND sh ${expect_2} 2 "${pattern}" ${ARGN})
  set_tests_properties(bad_input_${name} PROPERTIES LABELS graphs TIMEOUT 60)
endfunction()

# engrais-host: command-line errors (CLI11's own codes were 105-109), graph values, remaps.
engrais_expect_2(host_negative_duration "--duration" ${host} --graph ${demo} --duration -1)
engrais_expect_2(host_unknown_option "--bogus" ${host} --bogus)
engrais_expect_2(host_bad_clock "--clock" ${host} --graph ${demo} --clock sundial)
engrais_expect_2(host_huge_duration "--duration: 1e\\+300 s is not a usable duration" ${host} --graph ${demo} --duration 1e300)
engrais_expect_2(host_graph_duration_inf "bad_duration_inf.yaml:1:30: duration: inf s is not a usable duration" ${host} --graph ${here}/bad_duration_inf.yaml)
engrais_expect_2(host_graph_duration_huge "bad_duration_huge.yaml:1:30: duration: 1e\\+300 s" ${host} --graph ${here}/bad_duration_huge.yaml)
engrais_expect_2(host_period_inf "bad_period_inf.yaml:5:26: component 'counter': parameter 'period': must be positive and at most 1e\\+09 seconds" ${host} --graph ${here}/bad_period_inf.yaml)
engrais_expect_2(host_remap_unknown_port "bad_remap_port.yaml:5:13: component 'counter': remap of unknown port 'cuont'" ${host} --graph ${here}/bad_remap_port.yaml --check)
engrais_expect_2(host_remap_twice "bad_remap_twice.yaml:5:24: remap port 'count' of 'counter' given twice" ${host} --graph ${here}/bad_remap_twice.yaml --check)
engrais_expect_2(host_bad_namespace "bad_namespace.yaml:5:16: namespace 'front/2nd' has a segment starting with a digit" ${host} --graph ${here}/bad_namespace.yaml --check)

# engrais-sim
engrais_expect_2(sim_negative_seed "--seed: '-1' is negative" ${sim} --seed -1 --out ${out})
engrais_expect_2(sim_empty_out "--out" ${sim} --out "")
engrais_expect_2(sim_unwritable_out "cannot create the folder" ${sim} --out /proc/engrais-no)
engrais_expect_2(sim_huge_max_time "max-time: 1e\\+300 s is not a usable duration" ${sim} --max-time 1e300 --out ${out})
engrais_expect_2(sim_too_many_lanes "lanes 1000000: field 'engrais1' has 5 lanes" ${sim} --lanes 1000000 --out ${out})
engrais_expect_2(sim_zero_lanes "--lanes" ${sim} --lanes 0 --out ${out})
engrais_expect_2(sim_unknown_option "--bogus" ${sim} --bogus --out ${out})

# engrais-bench
engrais_expect_2(bench_empty_out "--out" ${bench} --out "")
engrais_expect_2(bench_unwritable_out "cannot create the folder" ${bench} --out /proc/engrais-no)
engrais_expect_2(bench_huge_max_time "--max-time" ${bench} --out ${out} --max-time 1e300)
engrais_expect_2(bench_too_many_lanes "field 'engrais1' has 5 lanes" ${bench} --out ${out} --fields engrais1 --lanes 1000000)
engrais_expect_2(bench_too_many_seeds "more than the 1000000" ${bench} --out ${out} --seeds 100000000)
engrais_expect_2(bench_negative_first_seed "--first-seed" ${bench} --out ${out} --first-seed -1)
