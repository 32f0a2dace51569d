# Factory calibration solve (issue 9): float32 device solve against synthetic positions
# from known errors, every refusal reason, and a double-precision Eigen reference.
set(FACTORY_CASE factory_case.c)
compass_unit_test(test_factory_solve test_factory_solve.c ${FACTORY_CASE})
compass_firmware_test(test_factory_session test_factory_session.c ${FACTORY_CASE})
target_link_libraries(test_factory_session PRIVATE compass_test_support)
compass_firmware_test(test_factory_solve_job test_factory_solve_job.c ${FACTORY_CASE})
add_executable(test_factory_vs_eigen test_factory_vs_eigen.cpp factory_eigen_reference.cpp ${FACTORY_CASE})
target_link_libraries(test_factory_vs_eigen PRIVATE compass_calib m)
target_include_directories(test_factory_vs_eigen PRIVATE ${EIGEN3_INCLUDE_DIR})
target_compile_options(test_factory_vs_eigen PRIVATE -Wall -Wextra -Werror -Wno-maybe-uninitialized)
add_test(NAME test_factory_vs_eigen COMMAND test_factory_vs_eigen)
# Benchmark (not a test): instruction count of one solve with valgrind --tool=callgrind.
add_executable(bench_factory ${CMAKE_SOURCE_DIR}/tools/bench_factory.c ${FACTORY_CASE})
target_include_directories(bench_factory PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(bench_factory PRIVATE compass_calib m)
target_compile_options(bench_factory PRIVATE -Wall -Wextra -Werror)
