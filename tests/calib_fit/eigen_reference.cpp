#include "eigen_reference.hpp"

#include <cmath>

using Eigen::Matrix3d;
using Eigen::MatrixXd;
using Eigen::Vector3d;
using Eigen::VectorXd;

namespace {

bool algebraic(const std::vector<Vector3d> &m, double expected, RefSolution &s)
{
    const int n = static_cast<int>(m.size());
    // Centred on the mean (not the first sample as calib/ does): in double the choice
    // does not matter, which is part of what the cross-check shows.
    Vector3d c0 = Vector3d::Zero();
    for (const auto &p : m) c0 += p;
    c0 /= n;
    double scale = 0.0;
    for (const auto &p : m) scale += (p - c0).norm();
    scale /= n;
    MatrixXd d(n, 10);
    for (int i = 0; i < n; i++) {
        Vector3d u = (m[i] - c0) / scale;
        d.row(i) << u.x() * u.x(), u.y() * u.y(), u.z() * u.z(), 2 * u.x() * u.y(),
            2 * u.x() * u.z(), 2 * u.y() * u.z(), 2 * u.x(), 2 * u.y(), 2 * u.z(), 1.0;
    }
    Eigen::JacobiSVD<MatrixXd> svd(d, Eigen::ComputeFullV);
    VectorXd v = svd.matrixV().col(9);
    Matrix3d q;
    q << v(0), v(3), v(4), v(3), v(1), v(5), v(4), v(5), v(2);
    Vector3d l(v(6), v(7), v(8));
    Vector3d uc = -q.inverse() * l;
    double gval = -l.dot(uc) - v(9);
    Matrix3d e = q / gval;
    Eigen::SelfAdjointEigenSolver<Matrix3d> es(e);
    if (es.eigenvalues().minCoeff() <= 0.0) return false;
    Matrix3d root = es.eigenvectors() * es.eigenvalues().cwiseSqrt().asDiagonal() *
                    es.eigenvectors().transpose();
    double natural = scale * std::cbrt(1.0 / root.determinant());
    s.field = expected > 0.0 ? expected : natural;
    s.w = root * (s.field / scale);
    s.h = c0 + scale * uc;
    return true;
}

void refine(const std::vector<Vector3d> &m, RefSolution &s)
{
    const int n = static_cast<int>(m.size());
    auto pack = [](const Vector3d &h, const Matrix3d &w) {
        Eigen::Matrix<double, 9, 1> p;
        p << h, w(0, 0), w(1, 1), w(2, 2), w(0, 1), w(0, 2), w(1, 2);
        return p;
    };
    auto unpack_w = [](const Eigen::Matrix<double, 9, 1> &p) {
        Matrix3d w;
        w << p(3), p(6), p(7), p(6), p(4), p(8), p(7), p(8), p(5);
        return w;
    };
    auto cost = [&](const Eigen::Matrix<double, 9, 1> &p) {
        Matrix3d w = unpack_w(p);
        double c = 0;
        for (const auto &x : m) {
            double r = (w * (x - p.head<3>())).norm() - s.field;
            c += r * r;
        }
        return c;
    };
    Eigen::Matrix<double, 9, 1> p = pack(s.h, s.w);
    double c = cost(p), lambda = 1e-3;
    for (int it = 0; it < 50; it++) {
        Eigen::Matrix<double, 9, 9> jtj = Eigen::Matrix<double, 9, 9>::Zero();
        Eigen::Matrix<double, 9, 1> jtr = Eigen::Matrix<double, 9, 1>::Zero();
        Matrix3d w = unpack_w(p);
        for (int i = 0; i < n; i++) {
            Vector3d dd = m[i] - p.head<3>();
            Vector3d y = w * dd;
            double rho = y.norm();
            Eigen::Matrix<double, 9, 1> j;
            j.head<3>() = -(w * y) / rho;
            j(3) = y.x() * dd.x() / rho;
            j(4) = y.y() * dd.y() / rho;
            j(5) = y.z() * dd.z() / rho;
            j(6) = (y.x() * dd.y() + y.y() * dd.x()) / rho;
            j(7) = (y.x() * dd.z() + y.z() * dd.x()) / rho;
            j(8) = (y.y() * dd.z() + y.z() * dd.y()) / rho;
            jtj += j * j.transpose();
            jtr += j * (rho - s.field);
        }
        Eigen::Matrix<double, 9, 9> lhs = jtj;
        lhs.diagonal() *= 1.0 + lambda;
        Eigen::Matrix<double, 9, 1> step = lhs.ldlt().solve(-jtr);
        double c2 = cost(p + step);
        if (c2 < c) {
            p += step;
            bool done = (c - c2) < 1e-14 * c;
            c = c2;
            lambda *= 0.1;
            if (done) break;
        } else {
            lambda *= 10.0;
        }
    }
    s.h = p.head<3>();
    s.w = unpack_w(p);
}

Matrix3d expmap(const Vector3d &w)
{
    double th = w.norm();
    if (th == 0.0) return Matrix3d::Identity();
    return Eigen::AngleAxisd(th, w / th).toRotationMatrix();
}

void rotation(const std::vector<Vector3d> &m, const std::vector<Vector3d> &g, RefSolution &s)
{
    const int n = static_cast<int>(m.size());
    std::vector<Vector3d> bu(n), gu(n);
    double sd = 0.0;
    for (int i = 0; i < n; i++) {
        bu[i] = (s.w * (m[i] - s.h)).normalized();
        gu[i] = g[i].normalized();
        sd += bu[i].dot(gu[i]);
    }
    sd /= n;
    Matrix3d r = Matrix3d::Identity();
    for (int it = 0; it < 30; it++) {
        Eigen::Matrix4d jtj = Eigen::Matrix4d::Zero();
        Eigen::Vector4d jtr = Eigen::Vector4d::Zero();
        for (int i = 0; i < n; i++) {
            Vector3d gb = r.transpose() * gu[i];
            double res = gb.dot(bu[i]) - sd;
            Eigen::Vector4d j;
            j << bu[i].cross(gb), -1.0;
            jtj += j * j.transpose();
            jtr += j * res;
        }
        Eigen::Vector4d step = jtj.ldlt().solve(-jtr);
        r = r * expmap(step.head<3>());
        sd += step(3);
        if (step.norm() < 1e-13) break;
    }
    s.r = r;
    s.sin_dip = sd;
}

}  // namespace

RefSolution ref_space_solve(const std::vector<Vector3d> &m, const std::vector<Vector3d> &g,
                            double expected_field)
{
    RefSolution s;
    if (m.size() < 10 || !algebraic(m, expected_field, s)) return s;
    refine(m, s);
    rotation(m, g, s);
    s.ok = true;
    return s;
}
