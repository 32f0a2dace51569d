# Board images, one per COMPASS_BOARD (the host build does not come here):
#   stm32l431   the product board         (preset arm)  -> build/arm/targets/stm32l431/firmware.elf
#   mps2-an386  the core under QEMU       (preset qemu) -> build/qemu/targets/mps2-an386/compass-qemu.elf
include(${CMAKE_SOURCE_DIR}/cmake/arm-image.cmake)

# The CPU flags reach the compiler through CMAKE_C_FLAGS' initial value (toolchain file);
# a CMAKE_C_FLAGS given on the command line replaces them. Refuse rather than build ARM-mode
# or soft-float objects for a Cortex-M4F.
if(NOT CMAKE_C_FLAGS MATCHES "-mcpu=" OR NOT CMAKE_C_FLAGS MATCHES "-mfloat-abi=hard")
    message(FATAL_ERROR "CMAKE_C_FLAGS ('${CMAKE_C_FLAGS}') lost the CPU flags of "
        "cmake/${COMPASS_CPU}.cmake; configure with --preset arm/qemu or keep them in it")
endif()

if(COMPASS_BOARD STREQUAL "stm32l431")
    add_subdirectory(stm32l431)
elseif(COMPASS_BOARD STREQUAL "mps2-an386")
    add_subdirectory(mps2-an386)
else()
    message(FATAL_ERROR "COMPASS_BOARD=${COMPASS_BOARD}: no such board under targets/")
endif()
