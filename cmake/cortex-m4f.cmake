# cortex-m4f.cmake — CPU flags for a Cortex-M4 with its single-precision FPU (STM32L4,
# QEMU mps2-an386). Kept apart from the toolchain file so another core is one new file
# defining COMPASS_CPU_FLAGS; cmake/arm-none-eabi.cmake puts them on every compile and
# link line (and so newlib's thumb/v7e-m+fp/hard multilib is the one linked).
#
# Hard-float ABI: float arguments travel in s0-s15 and the FPU does the math. The FPU is
# single precision only: a double is done in software, hence -Wdouble-promotion.
set(COMPASS_CPU_FLAGS "-mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard")
