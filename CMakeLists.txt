cmake_minimum_required(VERSION 3.25)
project(compass_module VERSION 0.1.0 LANGUAGES C ASM)

# Which image this build makes: host (compass-sim, tests), stm32l431 (the product board),
# mps2-an386 (the same core under QEMU).
set(COMPASS_BOARD "host" CACHE STRING "host | stm32l431 | mps2-an386")
option(COMPASS_SANITIZE "Build host code with ASan + UBSan" OFF)
option(COMPASS_FUZZ "Host: only the libFuzzer targets (clang), ASan + UBSan" OFF)
option(COMPASS_COVERAGE "Host: gcov instrumentation of the C code, unoptimised (scripts/coverage.sh)" OFF)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# Warnings for everything we write (-Wconversion included: implicit narrowing on a
# 32-bit MCU is a bug source). -Wdouble-promotion: the Cortex-M4F FPU is single
# precision, so an accidental double in calib/ or firmware/ is a silent slowdown.
# Products rounded before they are added, never fused (GCC's -ffp-contract=off, which ISO C
# mode already implies; clang contracts by default): the host and the Cortex-M4 then do the
# same float arithmetic, and calib/src/linalg_kernels.h's assembly matches its C.
add_compile_options($<$<COMPILE_LANGUAGE:C>:-ffp-contract=off>)

set(COMPASS_WARNINGS -Wall -Wextra -Werror -Wshadow -Wconversion -Wdouble-promotion -Wstrict-prototypes
    -Wmissing-prototypes -Wno-missing-field-initializers)

if(COMPASS_BOARD STREQUAL "host")
    enable_language(CXX)
    set(CMAKE_CXX_STANDARD 17)
    set(CMAKE_CXX_STANDARD_REQUIRED ON)
    if(COMPASS_SANITIZE)
        add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
        add_link_options(-fsanitize=address,undefined)
    endif()
    if(COMPASS_COVERAGE)
        # C only and at -O0 (after the build type's -O2), so lines and branches map 1:1;
        # the C++ references (Eigen) stay optimised.
        add_compile_options($<$<COMPILE_LANGUAGE:C>:--coverage> $<$<COMPILE_LANGUAGE:C>:-O0>)
        add_link_options(--coverage)
    endif()
    if(COMPASS_FUZZ)
        # Everything instrumented for coverage; only the fuzz binaries link libFuzzer.
        add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
            -fno-omit-frame-pointer)
        add_link_options(-fsanitize=address,undefined)
    endif()
endif()

# The product image links with LTO (-3.0 KiB of flash, docs/benchmarks.md). Its stack bound
# comes from the link-time code generation's own .su/.ci (the -fstack-usage
# -fcallgraph-info=su of the toolchain flags reach the LTO link: <elf>.ltrans<N>.ltrans.ci,
# read by tools/stack_report.py). The QEMU images stay without LTO: their link wraps
# app_poll and the solve steps for the instruction counts (--wrap and LTO do not mix).
option(COMPASS_LTO "product image (stm32l431) with link-time optimisation" ON)
if(COMPASS_BOARD STREQUAL "stm32l431" AND COMPASS_LTO)
    set(CMAKE_INTERPROCEDURAL_OPTIMIZATION ON)
endif()

add_subdirectory(calib)
add_subdirectory(hal)
add_subdirectory(firmware)

if(COMPASS_BOARD STREQUAL "host" AND COMPASS_FUZZ)
    add_subdirectory(host-sim)
    add_subdirectory(tests/support)
    add_subdirectory(tests/fuzz)
elseif(COMPASS_BOARD STREQUAL "host")
    add_subdirectory(host-sim)
    add_subdirectory(hal/linux)   # compass-linux (docs/linux.md)
    enable_testing()
    add_subdirectory(tests)
else()
    add_subdirectory(targets)
endif()
