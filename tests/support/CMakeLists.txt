# Shared test helpers (not a test area of its own): a RAM NOR flash with power-cut
# injection, a whole fake board HAL for driving the firmware, and an independent NMEA
# sentence checker. Link compass_test_support from any test.
add_library(compass_test_support STATIC fake_flash.c fake_board.c nmea_check.c)
target_include_directories(compass_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(compass_test_support PUBLIC compass_hal_api)
target_compile_options(compass_test_support PRIVATE ${COMPASS_WARNINGS})
