# The QEMU image: firmware core + the replay engine (host-sim/replay, the same sources
# compass-sim links) + semihosting I/O, for qemu-system-arm -M mps2-an386.
# Output: compass-qemu.elf (run it with host-sim/qemu-replay).
add_subdirectory(${CMAKE_SOURCE_DIR}/host-sim ${CMAKE_BINARY_DIR}/host-sim)

add_executable(compass-qemu
    main.c
    semihost.c
    sim_io_semihost.c
    line_source.c
    qemu_args.c
    startup_mps2_an386.c
    ${CMAKE_SOURCE_DIR}/targets/common/startup_common.c)
target_include_directories(compass-qemu PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}
    ${CMAKE_SOURCE_DIR}/targets/common)
target_compile_options(compass-qemu PRIVATE ${COMPASS_WARNINGS} -Wconversion -Wsign-conversion)
target_link_libraries(compass-qemu PRIVATE compass_replay compass_firmware compass_calib m)
compass_arm_image(compass-qemu
    LINKER_SCRIPT ${CMAKE_SOURCE_DIR}/linker/mps2-an386.ld
    FORBID ${COMPASS_FORBIDDEN_SYMBOLS})

# kernel-check: calib/src/linalg_kernels.h's assembly against the plain loops it replaced,
# on the emulated Cortex-M4 (tests/calib_fit/kernel_check.c; qemu_linalg_kernels_bit_exact).
add_executable(kernel-check
    kernel_check_main.c
    semihost.c
    startup_mps2_an386.c
    ${CMAKE_SOURCE_DIR}/targets/common/startup_common.c
    ${CMAKE_SOURCE_DIR}/tests/calib_fit/kernel_check.c)
target_include_directories(kernel-check PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}
    ${CMAKE_SOURCE_DIR}/targets/common ${CMAKE_SOURCE_DIR}/tests/calib_fit ${CMAKE_SOURCE_DIR}/calib/src)
target_compile_options(kernel-check PRIVATE ${COMPASS_WARNINGS} -Wconversion -Wsign-conversion)
compass_arm_image(kernel-check
    LINKER_SCRIPT ${CMAKE_SOURCE_DIR}/linker/mps2-an386.ld
    FORBID ${COMPASS_FORBIDDEN_SYMBOLS})

# compass-bench: the same replay with every app_poll timed by SysTick, for Cortex-M4
# instruction counts under qemu -icount shift=0 (tools/qemu_bench.sh, docs/benchmarks.md).
add_executable(compass-bench
    bench_main.c
    semihost.c
    sim_io_semihost.c
    line_source.c
    qemu_args.c
    startup_mps2_an386.c
    ${CMAKE_SOURCE_DIR}/targets/common/startup_common.c)
target_include_directories(compass-bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}
    ${CMAKE_SOURCE_DIR}/targets/common)
target_compile_options(compass-bench PRIVATE ${COMPASS_WARNINGS} -Wconversion -Wsign-conversion)
target_link_libraries(compass-bench PRIVATE compass_replay compass_firmware compass_calib m)
target_link_options(compass-bench PRIVATE -Wl,--wrap=app_poll -Wl,--wrap=mmc5983ma_emu_xfer
    -Wl,--wrap=adxl355_emu_xfer -Wl,--wrap=emu_board_feed -Wl,--wrap=cal_solve_job_step -Wl,--wrap=factory_solve_job_step)
compass_arm_image(compass-bench
    LINKER_SCRIPT ${CMAKE_SOURCE_DIR}/linker/mps2-an386.ld
    FORBID ${COMPASS_FORBIDDEN_SYMBOLS})
