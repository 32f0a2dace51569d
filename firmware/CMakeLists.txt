# firmware: the device core (main loop, protocol, sessions, parameter store), board-free.
# Boards link it with their HAL and their main().
file(GLOB FIRMWARE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.c)
add_library(compass_firmware STATIC ${FIRMWARE_SOURCES})
target_include_directories(compass_firmware PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(compass_firmware PUBLIC compass_calib compass_hal_api)
target_compile_options(compass_firmware PRIVATE ${COMPASS_WARNINGS})
target_compile_definitions(compass_firmware PRIVATE
    COMPASS_VERSION="${PROJECT_VERSION}" COMPASS_BUILD_ID="${COMPASS_BUILD_ID}")
