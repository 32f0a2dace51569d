# Tests of the scenario generator itself (host-sim/scenario-gen), independent of the
# firmware: each test runs the executable and checks its outputs against the documented
# physics, recomputed here in double precision.
if(TARGET scenario-gen)
    foreach(t test_scenario_physics test_scenario_cli test_scenario_vs_calib)
        compass_unit_test(${t} ${t}.cpp)
        add_dependencies(${t} scenario-gen)
        # Eigen as a system header: its internals trip -Wmaybe-uninitialized under -Werror.
        target_include_directories(${t} SYSTEM PRIVATE ${EIGEN3_INCLUDE_DIR})
        target_compile_definitions(${t} PRIVATE
            SCENARIO_GEN_PATH="$<TARGET_FILE:scenario-gen>"
            SCENARIO_DIR="${CMAKE_SOURCE_DIR}/host-sim/scenarios"
            SCENARIO_TEST_OUT_DIR="${CMAKE_CURRENT_BINARY_DIR}/out_${t}")
        file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/out_${t})
    endforeach()
endif()
