# On-site calibration math: float32 solvers against known distortions and a
# double-precision Eigen reference; plus the benchmark used for instruction counts.
set(CALFIT_SUPPORT synth.c space_case.c)

compass_unit_test(test_calib_space_fit test_space_fit.c ${CALFIT_SUPPORT})
compass_unit_test(test_calib_vs_eigen test_vs_eigen.cpp eigen_reference.cpp ${CALFIT_SUPPORT})
# Eigen's own headers trip GCC 12's -Wmaybe-uninitialized under -Werror (not our code).
set_source_files_properties(test_vs_eigen.cpp eigen_reference.cpp PROPERTIES
    COMPILE_OPTIONS "-Wno-maybe-uninitialized")
compass_unit_test(test_calib_plane test_plane.c ${CALFIT_SUPPORT})
