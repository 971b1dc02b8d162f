# Runs `rocklab synth shpb CASE/synth.toml`, reduces what it wrote with `rocklab shpb reduce`,
# and compares the reduction's summary.json with the synth truth (tolerances of issue 3). Also
# checks that a second reduce into the same folder is refused with exit code 2 and succeeds with
# --force.
set(work ${WORK}/${NAME})
file(REMOVE_RECURSE ${work})
file(MAKE_DIRECTORY ${work})
execute_process(COMMAND ${EXE} --quiet synth shpb ${CASE}/synth.toml --out ${work}/virtual RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "synth failed: ${rc}")
endif()
execute_process(COMMAND ${EXE} --quiet shpb reduce ${work}/virtual/shpb.toml --out ${work}/result RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "reduce failed: ${rc}")
endif()
include(${CMAKE_CURRENT_LIST_DIR}/compare_summaries.cmake)
compare_summaries(${work}/virtual/summary.json ${work}/result/summary.json
                  peak_stress_Pa 0.01 strain_rate_plateau_per_s 0.02 strain_at_peak 0.03)
execute_process(COMMAND ${EXE} --quiet shpb reduce ${work}/virtual/shpb.toml --out ${work}/result
                RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 2 OR NOT err MATCHES "rocklab: error: .*the output folder exists")
  message(FATAL_ERROR "a second reduce into the same folder gave ${rc}: ${err}")
endif()
execute_process(COMMAND ${EXE} --quiet --force shpb reduce ${work}/virtual/shpb.toml --out ${work}/result
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "reduce --force failed: ${rc}")
endif()
foreach(f summary.json history.csv waves.csv signals.png stress_strain_rate.png stress_strain.png forces.png)
  if(NOT EXISTS ${work}/result/${f})
    message(FATAL_ERROR "missing output ${f}")
  endif()
endforeach()
file(REMOVE_RECURSE ${work})
