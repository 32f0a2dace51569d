// eigen_reference.hpp — double-precision reference of the space calibration (same
// formulation as calib/: homogeneous 10-term fit via a full SVD of the design matrix,
// Levenberg-Marquardt on |W(m-h)| - M, dip-invariant Gauss-Newton for R), written
// independently with Eigen for the float32 cross-check. Test code only.
#ifndef TESTS_CALIB_FIT_EIGEN_REFERENCE_HPP
#define TESTS_CALIB_FIT_EIGEN_REFERENCE_HPP

#include <Eigen/Dense>
#include <vector>

struct RefSolution {
    bool ok = false;
    Eigen::Vector3d h = Eigen::Vector3d::Zero();
    Eigen::Matrix3d w = Eigen::Matrix3d::Identity();
    Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
    double field = 0.0;
    double sin_dip = 0.0;
    Eigen::Matrix3d a() const { return r * w; }
};

// expected_field > 0: scale W to it, else the geometric-mean radius.
RefSolution ref_space_solve(const std::vector<Eigen::Vector3d> &m,
                            const std::vector<Eigen::Vector3d> &g, double expected_field);

#endif
