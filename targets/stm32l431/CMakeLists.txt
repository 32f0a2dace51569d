# The product image: firmware core + the STM32L431 board HAL.
# Outputs firmware.elf / .bin / .hex / .map in this build directory.
add_executable(firmware
    main.c
    board_hal.c
    clock.c
    timebase.c
    usart2.c
    iwdg.c
    flash_nv.c
    bxcan.c
    bxcan_timing.c
    spi1.c
    board_sensors.c
    startup_stm32l431.c
    ${CMAKE_SOURCE_DIR}/targets/common/startup_common.c
    ${CMAKE_SOURCE_DIR}/targets/common/byte_ring.c
    ${CMAKE_SOURCE_DIR}/targets/common/dma_rx_ring.c)
target_include_directories(firmware PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}
    ${CMAKE_SOURCE_DIR}/targets/common)
# Board code is also held to -Wconversion (register arithmetic is where truncation bites).
target_compile_options(firmware PRIVATE ${COMPASS_WARNINGS} -Wconversion -Wsign-conversion)
target_link_libraries(firmware PRIVATE compass_firmware compass_drivers compass_calib m)
compass_arm_image(firmware
    LINKER_SCRIPT ${CMAKE_SOURCE_DIR}/linker/stm32l431xc.ld
    FORBID ${COMPASS_FORBIDDEN_SYMBOLS})

# cmake --build --preset arm --target firmware-memory: the memory table docs/ quotes
# (tools/memory_report.py), from this build: image, static RAM, struct sizes, worst stack.
add_library(memory_sizes OBJECT memory_sizes.c)
target_link_libraries(memory_sizes PRIVATE compass_firmware)
# A real object (not LTO bytecode), so that nm -S sees the arrays.
set_target_properties(memory_sizes PROPERTIES INTERPROCEDURAL_OPTIMIZATION OFF)
find_package(Python3 COMPONENTS Interpreter QUIET)
if(Python3_Interpreter_FOUND)
    set(STACK_TXT ${CMAKE_CURRENT_BINARY_DIR}/firmware.stack.txt)
    add_custom_target(firmware-memory
        COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/tools/stack_report.py ${CMAKE_BINARY_DIR}
            --elf $<TARGET_FILE:firmware> --objdump ${CMAKE_OBJDUMP} --nm ${CMAKE_NM} > ${STACK_TXT}
        COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/tools/memory_report.py --elf $<TARGET_FILE:firmware>
            --sizes $<TARGET_OBJECTS:memory_sizes> --stack-report ${STACK_TXT}
            --size ${CMAKE_SIZE} --nm ${CMAKE_NM}
        DEPENDS firmware memory_sizes
        VERBATIM)
endif()
