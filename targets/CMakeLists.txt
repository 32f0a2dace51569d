# Board images, one per COMPASS_BOARD (the host build does not come here):
#   stm32l431   the product board         (preset arm)  -> build/arm/targets/stm32l431/firmware.elf
#   mps2-an386  the core under QEMU       (preset qemu) -> build/qemu/targets/mps2-an386/compass-qemu.elf
include(${CMAKE_SOURCE_DIR}/cmake/arm-image.cmake)

if(COMPASS_BOARD STREQUAL "stm32l431")
    add_subdirectory(stm32l431)
elseif(COMPASS_BOARD STREQUAL "mps2-an386")
    add_subdirectory(mps2-an386)
else()
    message(FATAL_ERROR "COMPASS_BOARD=${COMPASS_BOARD}: no such board under targets/")
endif()
