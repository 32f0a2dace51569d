# On-site calibration math: float32 solvers against known distortions and a
# double-precision Eigen reference; plus the benchmark used for instruction counts.
set(CALFIT_SUPPORT synth.c space_case.c)

compass_unit_test(test_calib_space_fit test_space_fit.c ${CALFIT_SUPPORT})
compass_unit_test(test_trig test_trig.c)
# The fits' inner loops (calib/src/linalg_kernels.h) against the loops they replaced; the
# Cortex-M4 assembly runs the same check under QEMU (tests/qemu, qemu_linalg_kernels_bit_exact).
compass_unit_test(test_linalg_kernels test_linalg_kernels.c kernel_check.c)
target_include_directories(test_linalg_kernels PRIVATE ${CMAKE_SOURCE_DIR}/calib/src)
compass_unit_test(test_calib_vs_eigen test_vs_eigen.cpp eigen_reference.cpp ${CALFIT_SUPPORT})
# Eigen's own headers trip GCC 12's -Wmaybe-uninitialized under -Werror (not our code).
compass_unit_test(test_calib_rotation_acc_vs_eigen test_rotation_acc_vs_eigen.cpp ${CALFIT_SUPPORT})
set_source_files_properties(test_vs_eigen.cpp eigen_reference.cpp test_rotation_acc_vs_eigen.cpp PROPERTIES
    COMPILE_OPTIONS "-Wno-maybe-uninitialized")
compass_unit_test(test_calib_plane test_plane.c ${CALFIT_SUPPORT})
compass_unit_test(test_calib_plane_deck test_plane_deck.c ${CALFIT_SUPPORT})
# Issue 10 part 3: the PLANE_CIRCLE turn without points (heading bins, figures from moments).
compass_unit_test(test_calib_plane_turn test_plane_turn.c ${CALFIT_SUPPORT})

# Benchmark (not a test): instruction counts with valgrind --tool=callgrind.
add_executable(bench_calib ${CMAKE_SOURCE_DIR}/tools/bench_calib.c ${CALFIT_SUPPORT})
target_include_directories(bench_calib PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(bench_calib PRIVATE compass_calib m)
target_compile_options(bench_calib PRIVATE -Wall -Wextra -Werror)
compass_unit_test(test_calib_model_selection test_model_selection.c ${CALFIT_SUPPORT})
# Issue 10 part 3: the space solve from the accumulators alone (no retained points).
compass_unit_test(test_calib_space_moments test_space_moments.c ${CALFIT_SUPPORT})
# Issue 10 part 2: the noise behind the reported figure, the figure with reference headings.
compass_unit_test(test_calib_predict_noise test_predict_noise.c)
# Issue 10 part 2: the level plane figure's fit and reading terms.
compass_unit_test(test_calib_plane_level_figure test_plane_level_figure.c)
