# ctest wmm_coeffs_fresh: regenerate the WMM coefficient table from data/wmm/WMM2025.COF into
# the build tree and require it to equal the checked-in calib/src/wmm2025_coeffs.c byte for
# byte, so the table cannot drift from the data or the generator.
# Arguments: -DPYTHON=... -DSOURCE_DIR=<repo root> -DFRESH=<output file in the build tree>
execute_process(
    COMMAND ${PYTHON} ${SOURCE_DIR}/tools/gen_wmm_coeffs.py
            --cof ${SOURCE_DIR}/data/wmm/WMM2025.COF --output ${FRESH}
    RESULT_VARIABLE gen_result)
if(NOT gen_result EQUAL 0)
    message(FATAL_ERROR "tools/gen_wmm_coeffs.py failed (${gen_result})")
endif()
execute_process(
    COMMAND ${CMAKE_COMMAND} -E compare_files ${FRESH} ${SOURCE_DIR}/calib/src/wmm2025_coeffs.c
    RESULT_VARIABLE cmp_result)
if(NOT cmp_result EQUAL 0)
    message(FATAL_ERROR "calib/src/wmm2025_coeffs.c is stale: run python3 tools/gen_wmm_coeffs.py "
                        "(fresh output: ${FRESH})")
endif()
message(STATUS "calib/src/wmm2025_coeffs.c matches the generator output")
