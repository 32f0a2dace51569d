# The HAL interface is a header only; implementations live with their board
# (targets/<board>/, host-sim/).
add_library(compass_hal_api INTERFACE)
target_include_directories(compass_hal_api INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
