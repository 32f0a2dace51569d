# gpsd (Debian gpsd + gpsd-tools) reading compass-sim's output unmodified.
find_program(GPSFAKE gpsfake)
find_program(GPSPIPE gpspipe)
find_package(Python3 COMPONENTS Interpreter REQUIRED)
if(GPSFAKE AND GPSPIPE)
    add_test(NAME gpsd_att_matches_hdt
        COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/gpsd_att_test.py
                $<TARGET_FILE:compass-sim> ${CMAKE_SOURCE_DIR}/data/real/broad_01.log.csv)
    # One gpsd at a time: it binds a port.
    set_tests_properties(gpsd_att_matches_hdt PROPERTIES RUN_SERIAL TRUE TIMEOUT 180)
else()
    message(WARNING "gpsfake/gpspipe not found: the gpsd test is not registered (scripts/setup-debian.sh installs them)")
endif()
