# cortex-m4f.cmake — CPU flags for a Cortex-M4 with its single-precision FPU (STM32L4,
# QEMU mps2-an386). Kept apart from the toolchain file so another core is one new file.
#
# Hard-float ABI: float arguments travel in s0-s15 and the FPU does the math; the matching
# newlib multilib (thumb/v7e-m+fp/hard) is selected by these same flags at link time.
set(COMPASS_CPU_FLAGS "-mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard")

set(CMAKE_C_FLAGS_INIT "${CMAKE_C_FLAGS_INIT} ${COMPASS_CPU_FLAGS}")
set(CMAKE_CXX_FLAGS_INIT "${CMAKE_CXX_FLAGS_INIT} ${COMPASS_CPU_FLAGS}")
set(CMAKE_ASM_FLAGS_INIT "${CMAKE_ASM_FLAGS_INIT} ${COMPASS_CPU_FLAGS}")
set(CMAKE_EXE_LINKER_FLAGS_INIT "${CMAKE_EXE_LINKER_FLAGS_INIT} ${COMPASS_CPU_FLAGS}")
