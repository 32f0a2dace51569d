# Unit tests: cmocka (C) and, for the double-precision references, C++ with Eigen.
# Each area keeps its tests in tests/<area>/ with its own CMakeLists.txt calling
# compass_unit_test(); this file only finds the areas.
find_library(CMOCKA_LIBRARY cmocka REQUIRED)
find_path(CMOCKA_INCLUDE_DIR cmocka.h REQUIRED)
find_path(EIGEN3_INCLUDE_DIR Eigen/Dense PATH_SUFFIXES eigen3 REQUIRED)

# compass_unit_test(<name> <sources...>): one cmocka executable linked with calib only,
# one ctest entry. compass_firmware_test(): the same, also linked with the firmware core.
function(compass_unit_test name)
    add_executable(${name} ${ARGN})
    target_link_libraries(${name} PRIVATE compass_calib ${CMOCKA_LIBRARY} m)
    target_include_directories(${name} PRIVATE ${CMOCKA_INCLUDE_DIR} ${EIGEN3_INCLUDE_DIR}
        ${CMAKE_SOURCE_DIR}/tests/support)
    target_compile_options(${name} PRIVATE -Wall -Wextra -Werror)
    add_test(NAME ${name} COMMAND ${name})
    set_tests_properties(${name} PROPERTIES ENVIRONMENT "CMOCKA_MESSAGE_OUTPUT=STDOUT")
endfunction()

function(compass_firmware_test name)
    compass_unit_test(${name} ${ARGN})
    target_link_libraries(${name} PRIVATE compass_firmware)
endfunction()

set(COMPASS_SIM $<TARGET_FILE:compass-sim>)
set(SCENARIO_GEN $<TARGET_FILE:scenario-gen>)

file(GLOB TEST_AREAS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/CMakeLists.txt)
foreach(area_file ${TEST_AREAS})
    get_filename_component(area_dir ${area_file} DIRECTORY)
    add_subdirectory(${area_dir})
endforeach()
