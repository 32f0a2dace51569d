# arm-image.cmake — turns an executable target into a bare-metal image:
#   compass_arm_image(<target> LINKER_SCRIPT <file.ld> [FORBID <symbol>...])
# links it with the given script and a map file, then writes <name>.bin and <name>.hex next
# to <name>.elf, prints the size, and fails the build if any FORBID symbol was linked (the
# way we prove "no heap, no printf" on every build instead of by inspection).

# What a bare-metal image of ours must never contain: the heap and the printf family.
set(COMPASS_FORBIDDEN_SYMBOLS
    malloc _malloc_r calloc _calloc_r realloc _realloc_r free _free_r _sbrk _sbrk_r
    printf _printf_r sprintf _sprintf_r snprintf _snprintf_r vsnprintf _vsnprintf_r
    fprintf _fprintf_r vfprintf _vfprintf_r _svfprintf_r _printf_i puts _puts_r)

function(compass_arm_image target)
    cmake_parse_arguments(IMG "" "LINKER_SCRIPT" "FORBID" ${ARGN})
    if(NOT IMG_LINKER_SCRIPT)
        message(FATAL_ERROR "compass_arm_image(${target}): LINKER_SCRIPT is required")
    endif()
    get_target_property(out_name ${target} OUTPUT_NAME)
    if(NOT out_name)
        set(out_name ${target})
    endif()
    set_target_properties(${target} PROPERTIES SUFFIX ".elf" OUTPUT_NAME ${out_name}
        LINK_DEPENDS ${IMG_LINKER_SCRIPT})
    set(dir $<TARGET_FILE_DIR:${target}>)
    # nano.specs: the small newlib (string.h, math.h come from it); -nostartfiles: our
    # Reset_Handler is the entry, no crt0. No nosys.specs: with no _sbrk anywhere, a stray
    # malloc fails the link instead of quietly growing a heap.
    target_link_options(${target} PRIVATE
        -T${IMG_LINKER_SCRIPT} -nostartfiles --specs=nano.specs
        -Wl,-Map=${dir}/${out_name}.map,--cref)
    add_custom_command(TARGET ${target} POST_BUILD
        COMMAND ${CMAKE_OBJCOPY} -O binary $<TARGET_FILE:${target}> ${dir}/${out_name}.bin
        COMMAND ${CMAKE_OBJCOPY} -O ihex $<TARGET_FILE:${target}> ${dir}/${out_name}.hex
        COMMAND ${CMAKE_SIZE} -A -x $<TARGET_FILE:${target}>
        COMMAND ${CMAKE_COMMAND} -DNM=${CMAKE_NM} -DELF=$<TARGET_FILE:${target}>
            "-DFORBID=${IMG_FORBID}" -P ${CMAKE_SOURCE_DIR}/cmake/check-forbidden-symbols.cmake
        BYPRODUCTS ${CMAKE_CURRENT_BINARY_DIR}/${out_name}.bin
            ${CMAKE_CURRENT_BINARY_DIR}/${out_name}.hex ${CMAKE_CURRENT_BINARY_DIR}/${out_name}.map
        COMMENT "${out_name}: bin, hex, size, forbidden-symbol check"
        VERBATIM)
    # cmake --build <dir> --target <target>-stack: worst-case stack (tools/stack_report.py).
    find_package(Python3 COMPONENTS Interpreter QUIET)
    if(Python3_Interpreter_FOUND)
        add_custom_target(${target}-stack
            COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/tools/stack_report.py
                ${CMAKE_BINARY_DIR} --elf $<TARGET_FILE:${target}>
                --objdump ${CMAKE_OBJDUMP} --nm ${CMAKE_NM}
            DEPENDS ${target} VERBATIM)
    endif()
endfunction()
