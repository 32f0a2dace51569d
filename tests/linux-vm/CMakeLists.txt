# The VM test (docs/linux.md): a Debian kernel under QEMU TCG runs vm_check (and compass-linux
# when built) against vcan0, gpio-sim and i2c-stub. Only in the plain host build: its
# binaries are static, which the ASan/UBSan and coverage builds cannot link.
if(COMPASS_SANITIZE OR COMPASS_COVERAGE)
    return()
endif()

set(COMPASS_VM_CACHE "${CMAKE_SOURCE_DIR}/build/linux-vm-cache" CACHE PATH
    "Where the VM test keeps the downloaded Debian kernel (shared between builds)")
find_package(Threads REQUIRED)

add_executable(vm_check vm_check.c vm_smoke.c vm_compass.c vm_chips.c vm_io.c vm_attitude.c)
add_executable(vcan_add vcan_add.c)
foreach(t vm_check vcan_add)
    target_compile_options(${t} PRIVATE ${COMPASS_WARNINGS})
    target_compile_definitions(${t} PRIVATE _GNU_SOURCE)
    target_link_options(${t} PRIVATE -static)
endforeach()
target_link_libraries(vm_check PRIVATE Threads::Threads m)

set(vm_compass_arg)
if(TARGET compass-linux-static)
    set(vm_compass_arg --compass-linux $<TARGET_FILE:compass-linux-static>)
endif()
add_test(NAME linux_vm
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run-vm-test.sh
        --cache ${COMPASS_VM_CACHE} --work ${CMAKE_CURRENT_BINARY_DIR}/vm
        --vm-check $<TARGET_FILE:vm_check> --vcan-add $<TARGET_FILE:vcan_add> ${vm_compass_arg})
set_tests_properties(linux_vm PROPERTIES SKIP_RETURN_CODE 77 LABELS vm TIMEOUT 900)
