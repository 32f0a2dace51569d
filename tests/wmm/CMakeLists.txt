# World Magnetic Model 2025 (calib/src/wmm*.c): NOAA's test tables, properties, dates,
# generated-table freshness, and a host benchmark (not a test) for callgrind.
# Tests read NOAA's files from the repository copy, never from outside the tree.
set(WMM_DATA_DIR ${CMAKE_SOURCE_DIR}/data/wmm)

compass_unit_test(wmm_noaa_table test_wmm_noaa_table.c wmm_test_data.c)
target_compile_definitions(wmm_noaa_table PRIVATE WMM_TEST_DATA_DIR="${WMM_DATA_DIR}")

compass_unit_test(wmm_properties test_wmm_properties.c wmm_test_data.c)
target_compile_definitions(wmm_properties PRIVATE WMM_TEST_DATA_DIR="${WMM_DATA_DIR}")

compass_unit_test(wmm_date test_wmm_date.c)

find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME wmm_coeffs_fresh
    COMMAND ${CMAKE_COMMAND} -DPYTHON=${Python3_EXECUTABLE} -DSOURCE_DIR=${CMAKE_SOURCE_DIR}
            -DFRESH=${CMAKE_CURRENT_BINARY_DIR}/wmm2025_coeffs.fresh.c
            -P ${CMAKE_CURRENT_SOURCE_DIR}/check_coeffs_fresh.cmake)

# bench_wmm: N evaluations for `valgrind --tool=callgrind` (docs/wmm.md); not a ctest.
add_executable(bench_wmm ${CMAKE_SOURCE_DIR}/tools/bench_wmm.c)
target_link_libraries(bench_wmm PRIVATE compass_calib m)
target_compile_options(bench_wmm PRIVATE ${COMPASS_WARNINGS})
