# compass-linux: the firmware core on embedded Linux (docs/linux.md). Host builds only.
#   compass-linux         dynamically linked (and under host-asan with the sanitizers)
#   compass-linux-static  one static executable (glibc and libgpiod linked in), for a
#                         board or a VM without the build's libraries
option(COMPASS_LINUX_STATIC "Also build compass-linux-static" ON)

# libgpiod 2 (the v2 uAPI; Debian bookworm-backports, scripts/setup-debian.sh). Without it
# compass-linux still builds and refuses --gpiochip with a message.
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
    pkg_check_modules(GPIOD QUIET libgpiod>=2.0)
endif()
if(NOT GPIOD_FOUND)
    message(WARNING "libgpiod >= 2 not found: compass-linux without data-ready lines "
        "(scripts/setup-debian.sh installs libgpiod-dev from bookworm-backports)")
endif()

add_library(compass_linux_hal STATIC
    linux_clock.c
    i2c_bus.c
    spidev_bus.c
    gpio_drdy.c
    socketcan.c
    serial_port.c
    param_file.c
    replay_source.c
    linux_options.c
    linux_hal.c
    linux_loop.c)
target_include_directories(compass_linux_hal PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(compass_linux_hal PUBLIC compass_drivers compass_firmware compass_log_parser)
# POSIX and Linux interfaces (signalfd, timerfd, getline, termios speeds) under -std=c11.
target_compile_definitions(compass_linux_hal PUBLIC _GNU_SOURCE)
target_compile_options(compass_linux_hal PRIVATE ${COMPASS_WARNINGS})
if(GPIOD_FOUND)
    target_compile_definitions(compass_linux_hal PRIVATE COMPASS_HAVE_GPIOD=1)
    target_include_directories(compass_linux_hal PRIVATE ${GPIOD_INCLUDE_DIRS})
    target_link_directories(compass_linux_hal PUBLIC ${GPIOD_LIBRARY_DIRS})
    # By name, not by path: the static executable then picks libgpiod.a.
    target_link_libraries(compass_linux_hal PUBLIC ${GPIOD_LIBRARIES})
endif()

add_executable(compass-linux compass_linux_main.c)
target_link_libraries(compass-linux PRIVATE compass_linux_hal m)
target_compile_options(compass-linux PRIVATE ${COMPASS_WARNINGS})
target_compile_definitions(compass-linux PRIVATE COMPASS_VERSION="${PROJECT_VERSION}")

if(COMPASS_LINUX_STATIC AND NOT COMPASS_SANITIZE AND NOT COMPASS_COVERAGE AND NOT COMPASS_FUZZ)
    add_executable(compass-linux-static compass_linux_main.c)
    target_link_libraries(compass-linux-static PRIVATE compass_linux_hal m)
    target_compile_options(compass-linux-static PRIVATE ${COMPASS_WARNINGS})
    target_compile_definitions(compass-linux-static PRIVATE COMPASS_VERSION="${PROJECT_VERSION}")
    target_link_options(compass-linux-static PRIVATE -static)
endif()
