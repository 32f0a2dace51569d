# compass-cal (tools/compass-cal) driven against compass-sim through a pseudo-terminal:
# Debian's python3-pytest with python3-serial/numpy/matplotlib (scripts/setup-debian.sh).
add_test(NAME compass_cal_pytest
    COMMAND ${CMAKE_COMMAND} -E env COMPASS_SIM=$<TARGET_FILE:compass-sim>
            SCENARIO_GEN=$<TARGET_FILE:scenario-gen>
            /usr/bin/python3 -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR})
# Serial: the replays are paced by the wall clock at 50x, where 2.5 s holds last 50 ms;
# the suite's own parallel jobs should not compete with the tool's reaction time.
set_tests_properties(compass_cal_pytest PROPERTIES TIMEOUT 240 RUN_SERIAL TRUE)
