# calib: pure float32 C math. No HAL, no I/O, no heap: only <math.h>, <string.h>, <stdint.h>.
file(GLOB CALIB_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.c)
add_library(compass_calib STATIC ${CALIB_SOURCES})
target_include_directories(compass_calib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_options(compass_calib PRIVATE ${COMPASS_WARNINGS})
if(COMPASS_BOARD STREQUAL "host")
    target_link_libraries(compass_calib PUBLIC m)
endif()
