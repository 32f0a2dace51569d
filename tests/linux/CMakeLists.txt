# compass-linux (hal/linux): unit tests with fakes for what this host lacks (I2C adapters,
# CAN controllers), a real pty for termios, the parameter file under kill -9, and the
# replay through compass-linux on a pty against compass-sim. The VM test (real kernel:
# vcan, gpio-sim, i2c-stub) is separate.
foreach(t i2c_bus serial_port param_file options socketcan_status)
    compass_firmware_test(test_linux_${t} test_linux_${t}.c)
    target_link_libraries(test_linux_${t} PRIVATE compass_linux_hal compass_sensor_emu)
endforeach()

set_tests_properties(test_linux_serial_port PROPERTIES SKIP_RETURN_CODE 77)

find_package(Python3 COMPONENTS Interpreter REQUIRED)
add_test(NAME linux_param_kill9
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/param_kill_test.py
        --linux $<TARGET_FILE:compass-linux> --sim ${COMPASS_SIM}
        --log ${CMAKE_SOURCE_DIR}/examples/example_seed12.log.csv)
add_test(NAME linux_pty_replay_matches_sim
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/pty_replay_test.py
        --linux $<TARGET_FILE:compass-linux> --sim ${COMPASS_SIM}
        --log ${CMAKE_SOURCE_DIR}/examples/example_seed12.log.csv)
add_test(NAME linux_cli_and_signals
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cli_signals_test.py
        --linux $<TARGET_FILE:compass-linux> --sim ${COMPASS_SIM}
        --log ${CMAKE_SOURCE_DIR}/examples/example_seed12.log.csv)
# 77: the test could not run here (e.g. no pseudo-terminals): reported as skipped.
set_tests_properties(linux_param_kill9 linux_pty_replay_matches_sim PROPERTIES SKIP_RETURN_CODE 77
    TIMEOUT 300)
