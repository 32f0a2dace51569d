# ICD §7: the firmware built for Cortex-M4F and run on QEMU (host-sim/qemu-replay) must
# agree with compass-sim on the same inputs. Needs the qemu preset built first:
#   cmake --preset qemu && cmake --build --preset qemu
# and is registered only when qemu-system-arm and that image exist at configure time.
set(COMPASS_QEMU_ELF "${CMAKE_SOURCE_DIR}/build/qemu/targets/mps2-an386/compass-qemu.elf"
    CACHE FILEPATH "QEMU image (compass-qemu.elf) for the qemu-replay comparison test")
find_program(QEMU_SYSTEM_ARM qemu-system-arm)
find_package(Python3 COMPONENTS Interpreter)

if(NOT QEMU_SYSTEM_ARM OR NOT Python3_Interpreter_FOUND)
    message(STATUS "qemu-replay test not registered: qemu-system-arm or python3 not found")
elseif(NOT EXISTS "${COMPASS_QEMU_ELF}")
    message(STATUS "qemu-replay test not registered: no ${COMPASS_QEMU_ELF} "
        "(build the qemu preset first, then re-configure)")
else()
    set(scenario_args "")
    if(TARGET scenario-gen)
        set(scenario_args --scenario-gen $<TARGET_FILE:scenario-gen>
            --scenario ${CMAKE_SOURCE_DIR}/host-sim/scenarios/handheld_wobble.scn
            --cal-scenario ${CMAKE_SOURCE_DIR}/tests/replay/scenarios/plane_deck_roll10.scn)
    endif()
    add_test(NAME qemu_replay_matches_compass_sim
        COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/compare_replays.py
            --compass-sim $<TARGET_FILE:compass-sim>
            --qemu-replay ${CMAKE_SOURCE_DIR}/host-sim/qemu-replay
            --elf ${COMPASS_QEMU_ELF}
            --data-dir ${CMAKE_CURRENT_SOURCE_DIR}
            --work-dir ${CMAKE_CURRENT_BINARY_DIR}/work
            ${scenario_args})
    set_tests_properties(qemu_replay_matches_compass_sim PROPERTIES
        SKIP_RETURN_CODE 77 TIMEOUT 600
        ENVIRONMENT "QEMU_SYSTEM_ARM=${QEMU_SYSTEM_ARM}")
    # Issue 14: the CAN frames too (ISO request and a command over CAN, candump -L out).
    add_test(NAME qemu_can_matches_compass_sim
        COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/compare_can.py $<TARGET_FILE:compass-sim>
            ${CMAKE_SOURCE_DIR}/host-sim/qemu-replay ${COMPASS_QEMU_ELF}
            ${CMAKE_CURRENT_SOURCE_DIR}/level_turn.csv ${CMAKE_CURRENT_BINARY_DIR}/work_can)
    set_tests_properties(qemu_can_matches_compass_sim PROPERTIES
        SKIP_RETURN_CODE 77 TIMEOUT 600
        ENVIRONMENT "QEMU_SYSTEM_ARM=${QEMU_SYSTEM_ARM}")
    # The fits' inner loops in Cortex-M4 assembly, bit for bit against the plain C loops
    # they replaced (calib/src/linalg_kernels.h, tests/calib_fit/kernel_check.c).
    set(COMPASS_KERNEL_CHECK_ELF "${CMAKE_SOURCE_DIR}/build/qemu/targets/mps2-an386/kernel-check.elf")
    if(EXISTS "${COMPASS_KERNEL_CHECK_ELF}")
        add_test(NAME qemu_linalg_kernels_bit_exact
            COMMAND ${QEMU_SYSTEM_ARM} -M mps2-an386 -nographic -monitor none -serial none
                -semihosting-config enable=on,target=native -kernel ${COMPASS_KERNEL_CHECK_ELF})
        set_tests_properties(qemu_linalg_kernels_bit_exact PROPERTIES TIMEOUT 120
            PASS_REGULAR_EXPRESSION "20000 cases, 0 differ")
    endif()
    # Issue 15: output cadence through SPACE_ROTATION, SPACE_POINTS and factory solves at 50 Hz
    # (compass-bench's per-poll instruction trace, scheduled at 16 MHz).
    set(COMPASS_BENCH_ELF "${CMAKE_SOURCE_DIR}/build/qemu/targets/mps2-an386/compass-bench.elf")
    if(EXISTS "${COMPASS_BENCH_ELF}" AND TARGET scenario-gen)
        add_test(NAME qemu_cadence_during_solve
            COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cadence_test.py
                --compass-sim $<TARGET_FILE:compass-sim> --scenario-gen $<TARGET_FILE:scenario-gen>
                --replay-case ${CMAKE_SOURCE_DIR}/tests/replay/replay_case.py
                --factory-test ${CMAKE_SOURCE_DIR}/tests/replay/factory_procedure_test.py
                --qemu-bench ${CMAKE_SOURCE_DIR}/tools/qemu_bench.sh --elf ${COMPASS_BENCH_ELF}
                --scenarios ${CMAKE_SOURCE_DIR}/tests/replay/scenarios)
        set_tests_properties(qemu_cadence_during_solve PROPERTIES
            SKIP_RETURN_CODE 77 TIMEOUT 900
            ENVIRONMENT "QEMU_SYSTEM_ARM=${QEMU_SYSTEM_ARM}")
    endif()
endif()
