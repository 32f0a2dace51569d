# scenario-gen: host-only tool that writes ICD §2 sensor logs plus ground truth from a
# double-precision physical model (docs/scenario-gen.md). C++17 + Eigen; it deliberately
# does not use calib/ so that replay tests compare two independent implementations.
find_path(EIGEN3_INCLUDE_DIR Eigen/Dense PATH_SUFFIXES eigen3 REQUIRED)

add_library(scenario_gen_core STATIC
    scenario_parser.cpp
    attitude_program.cpp
    mount_table.cpp
    sensor_model.cpp
    output_writer.cpp)
target_include_directories(scenario_gen_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(scenario_gen_core SYSTEM PUBLIC ${EIGEN3_INCLUDE_DIR})
target_compile_options(scenario_gen_core PRIVATE -Wall -Wextra -Werror -Wshadow)

add_executable(scenario-gen main.cpp)
target_link_libraries(scenario-gen PRIVATE scenario_gen_core)
target_compile_options(scenario-gen PRIVATE -Wall -Wextra -Werror -Wshadow)
