# On-site calibration math: float32 solvers against known distortions and a
# double-precision Eigen reference; plus the benchmark used for instruction counts.
set(CALFIT_SUPPORT synth.c space_case.c)

compass_unit_test(test_calib_space_fit test_space_fit.c ${CALFIT_SUPPORT})
