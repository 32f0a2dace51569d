# Register-level emulators of the board's sensor chips and the emulated board
# (--emulate-sensors); portable, so the QEMU image can link them too.
add_library(compass_sensor_emu STATIC emu/mmc5983ma_emu.c emu/adxl355_emu.c emu/emu_board.c
    emu/emu_replay.c emu/emu_fault.c)
target_include_directories(compass_sensor_emu PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/emu
    ${CMAKE_CURRENT_SOURCE_DIR}/replay)
target_link_libraries(compass_sensor_emu PUBLIC compass_drivers compass_firmware m)
target_compile_options(compass_sensor_emu PRIVATE ${COMPASS_WARNINGS})

# host-sim: the replay engine (portable: also linked into the QEMU image), compass-sim, and
# the scenario generator.
# The ICD §2 log parser on its own: compass_replay and compass-linux --replay share it.
add_library(compass_log_parser STATIC replay/log_parser.c replay/decimal_double.c)
target_include_directories(compass_log_parser PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/replay)
target_link_libraries(compass_log_parser PUBLIC compass_firmware)
target_compile_options(compass_log_parser PRIVATE ${COMPASS_WARNINGS})
add_library(compass_replay STATIC replay/sim_runner.c replay/replay_hal.c replay/candump.c)
target_include_directories(compass_replay PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/replay)
target_link_libraries(compass_replay PUBLIC compass_log_parser compass_firmware compass_sensor_emu)
target_compile_options(compass_replay PRIVATE ${COMPASS_WARNINGS})

if(COMPASS_BOARD STREQUAL "host" AND NOT COMPASS_FUZZ)
    # live_serial.c is POSIX (ptys, wall-clock pacing): compass-sim only, not the QEMU image.
    add_executable(compass-sim compass_sim_main.c replay/live_serial.c)
    # ptys (posix_openpt, ptsname) and nanosleep need the POSIX/GNU declarations of glibc.
    set_source_files_properties(replay/live_serial.c PROPERTIES COMPILE_DEFINITIONS _GNU_SOURCE)
    target_include_directories(compass-sim PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_link_libraries(compass-sim PRIVATE compass_replay m)
    target_compile_options(compass-sim PRIVATE ${COMPASS_WARNINGS})

    file(GLOB SCENARIO_GEN_DIRS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/scenario-gen/CMakeLists.txt)
    if(SCENARIO_GEN_DIRS)
        add_subdirectory(scenario-gen)
    endif()
endif()
