# Issue 13: the attitude estimator against analytic cases (calib only), and its firmware
# integration (SET/GET,FILTER, config migration, $HCROT) through the real main loop.
compass_unit_test(test_angle_tracker test_angle_tracker.c)
compass_firmware_test(test_estimator_firmware test_estimator_firmware.c)
target_link_libraries(test_estimator_firmware PRIVATE compass_test_support)

# Not a test: the settle after eased moves and the false-restart rate (docs/estimator.md).
add_executable(bench_settle ${CMAKE_SOURCE_DIR}/tools/bench_settle.c)
target_link_libraries(bench_settle PRIVATE compass_calib m)
target_compile_options(bench_settle PRIVATE -Wall -Wextra -Werror)
