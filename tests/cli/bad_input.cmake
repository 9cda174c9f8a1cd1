# The CLI's contract, end to end: bad input gets one clear FILE:LINE:COL message,
# exit 2 and nothing written; a failed expectation exits 1 naming it; a good run
# leaves complete files only. Run as: cmake -DTL=... -DSRC=... -DWORK=... -P bad_input.cmake
file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}")
set(PAPER "${SRC}/scenarios/paper/elhadri-braking.yaml")
set(failures 0)

function(expect_run name code pattern)  # ARGN: the command line after the executable
  set(out "${WORK}/${name}-out")
  execute_process(COMMAND "${TL}" ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE so ERROR_VARIABLE se)
  if(NOT rc EQUAL code)
    message(SEND_ERROR "${name}: exit ${rc}, expected ${code}\nstdout: ${so}\nstderr: ${se}")
  endif()
  if(NOT "${so}${se}" MATCHES "${pattern}")
    message(SEND_ERROR "${name}: output does not match '${pattern}'\nstdout: ${so}\nstderr: ${se}")
  endif()
endfunction()

function(expect_nothing_written name)
  if(EXISTS "${WORK}/${name}-out")
    message(SEND_ERROR "${name}: bad input must write nothing, but ${WORK}/${name}-out exists")
  endif()
endfunction()

# A scenario with a typo in a key.
file(READ "${PAPER}" text)
string(REPLACE "  wheel_radius: 0.3" "  wheel_radious: 0.3" typo "${text}")
file(WRITE "${WORK}/typo.yaml" "${typo}")
expect_run(typo 2 "typo.yaml:[0-9]+:3: unknown key 'wheel_radious' in 'vehicle' \\(expected one of" run "${WORK}/typo.yaml" --out "${WORK}/typo-out")
expect_nothing_written(typo)

file(WRITE "${WORK}/empty.yaml" "")
expect_run(empty 2 "empty.yaml:1:1: empty scenario" run "${WORK}/empty.yaml" --out "${WORK}/empty-out")
expect_nothing_written(empty)

file(WRITE "${WORK}/garbage.yaml" "name: [a, b\nvehicle: {\n")
expect_run(garbage 2 "garbage.yaml:[0-9]+:[0-9]+: not valid YAML" run "${WORK}/garbage.yaml" --out "${WORK}/garbage-out")
expect_nothing_written(garbage)

string(REPLACE "  mass: 400" "  mass: 400\n  mass: 410" dup "${text}")
file(WRITE "${WORK}/dup.yaml" "${dup}")
expect_run(dup 2 "dup.yaml:[0-9]+:3: duplicate key 'mass'" run "${WORK}/dup.yaml" --out "${WORK}/dup-out")
expect_nothing_written(dup)

expect_run(missing 2 "nope.yaml:1:1: cannot open" run "${WORK}/nope.yaml" --out "${WORK}/missing-out")
expect_nothing_written(missing)
expect_run(badset 2 "--set road.mu=-0.2: 'road.mu' must be > 0" run "${PAPER}" --set road.mu=-0.2 --out "${WORK}/badset-out")
expect_nothing_written(badset)
expect_run(badset2 2 "--set controller.tpye=none: unknown key 'tpye'" compare "${PAPER}" --set controller.tpye=none --out "${WORK}/badset2-out")
expect_nothing_written(badset2)
expect_run(usage 2 "unknown command 'runn'" runn "${PAPER}")
expect_run(usage2 2 "unknown option '--outt'" run "${PAPER}" --outt x)

# A bound that cannot hold: exit 1, the failed expectation named with its bound and value.
expect_run(failing 1 "expectation failed: max_slip = 1(\\.0+[0-9]*)?, bound \\[null, 0.01\\]" run "${PAPER}" --set "expect={max_slip: {max: 0.01}}" --out "${WORK}/failing-out" --quiet)
file(READ "${WORK}/failing-out/summary.json" summary)
if(NOT summary MATCHES "\"status\": \"expectation_failed\"")
  message(SEND_ERROR "failing: summary.json does not say expectation_failed")
endif()

# A state that blows up (a 1e-300 kg plant): exit 3, the time named, summary says so.
expect_run(nonfinite 3 "non-finite at t = 0.00" run "${PAPER}" --set sim.plant=ode --set vehicle.mass=1e-300
           --set vehicle.wheel_mass=1e-301 --out "${WORK}/nonfinite-out" --quiet)
file(READ "${WORK}/nonfinite-out/summary.json" nf)
if(NOT nf MATCHES "\"status\": \"non_finite\"")
  message(SEND_ERROR "nonfinite: summary.json does not say non_finite")
endif()

# A good run: complete files, no .part left behind.
expect_run(good 0 "slip within band" run "${PAPER}" --out "${WORK}/good-out")
foreach(f timeseries.csv summary.json)
  if(NOT EXISTS "${WORK}/good-out/${f}")
    message(SEND_ERROR "good: ${f} missing")
  endif()
endforeach()
file(GLOB parts "${WORK}/good-out/*.part")
if(parts)
  message(SEND_ERROR "good: left ${parts}")
endif()

# compare: both runs, the report and the figures.
expect_run(compare 0 "report:" compare "${PAPER}" --out "${WORK}/compare-out")
foreach(f on/timeseries.csv off/timeseries.csv on/summary.json off/summary.json comparison.json comparison.md
          plots/speeds.png plots/slip.png plots/mu.png plots/brake_torque.png plots/control.png)
  if(NOT EXISTS "${WORK}/compare-out/${f}")
    message(SEND_ERROR "compare: ${f} missing")
  endif()
endforeach()
file(READ "${WORK}/compare-out/off/summary.json" off)
if(NOT off MATCHES "\"controller\": \"none\"")
  message(SEND_ERROR "compare: the off run is not controller none")
endif()
