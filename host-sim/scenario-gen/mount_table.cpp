// mount_table.cpp — the 24 mountings (see mount_table.h for the convention).
#include "mount_table.h"

#include <cctype>

namespace scen {
namespace {

const char *const kAxisNames[6] = {"+X", "-X", "+Y", "-Y", "+Z", "-Z"};

Eigen::Vector3d axis_vector(int code)
{
    Eigen::Vector3d v = Eigen::Vector3d::Zero();
    v(code / 2) = (code % 2 == 0) ? 1.0 : -1.0;
    return v;
}

}  // namespace

int mount_axis_code(const std::string &name)
{
    if (name.size() != 2) {
        return -1;
    }
    for (int code = 0; code < 6; ++code) {
        if (name[0] == kAxisNames[code][0] &&
            std::toupper(static_cast<unsigned char>(name[1])) == kAxisNames[code][1]) {
            return code;
        }
    }
    return -1;
}

int mount_index_of(int sx_code, int sy_code)
{
    if (sx_code < 0 || sx_code > 5 || sy_code < 0 || sy_code > 5 || sx_code / 2 == sy_code / 2) {
        return -1;
    }
    int j = 0;
    for (int code = 0; code < 6; ++code) {
        if (code / 2 == sx_code / 2) {
            continue;  // parallel to sx
        }
        if (code == sy_code) {
            return 4 * sx_code + j;
        }
        ++j;
    }
    return -1;
}

std::string mount_name(int index)
{
    for (int sx = 0; sx < 6; ++sx) {
        for (int sy = 0; sy < 6; ++sy) {
            if (mount_index_of(sx, sy) == index && index >= 0) {
                return std::string(kAxisNames[sx]) + "," + kAxisNames[sy];
            }
        }
    }
    return "";
}

Eigen::Matrix3d mount_rotation(int index)
{
    for (int sx = 0; sx < 6; ++sx) {
        for (int sy = 0; sy < 6; ++sy) {
            if (index >= 0 && mount_index_of(sx, sy) == index) {
                Eigen::Matrix3d r;
                r.col(0) = axis_vector(sx);
                r.col(1) = axis_vector(sy);
                r.col(2) = r.col(0).cross(r.col(1));
                return r;
            }
        }
    }
    return Eigen::Matrix3d::Identity();
}

}  // namespace scen
