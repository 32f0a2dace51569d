// mount_table.h — the 24 axis-aligned mountings of ICD §5 SET,MOUNT, in double precision.
// Same conventions as calib/mounting.h (written independently): the compass X and Y axes
// point along carrier axes sx, sy; v_carrier = R·v_compass with columns e(sx), e(sy),
// e(sx)×e(sy). Index = 4·i(sx) + j, i over +X −X +Y −Y +Z −Z, j counting (same order) the
// axes perpendicular to sx. Index 0 is (+X, +Y), the identity.
#ifndef SCENARIO_GEN_MOUNT_TABLE_H
#define SCENARIO_GEN_MOUNT_TABLE_H

#include <Eigen/Dense>
#include <string>

namespace scen {

constexpr int kMountCount = 24;

// Axis code 0..5 of "+X" .. "-Z" (also accepts lower case), or -1.
int mount_axis_code(const std::string &name);
// Index of the pair of axis codes, or -1 when parallel or out of range.
int mount_index_of(int sx_code, int sy_code);
// Name "sx,sy" (e.g. "+X,+Y") of an index; "" when out of range.
std::string mount_name(int index);
// Rotation compass -> carrier; identity when out of range.
Eigen::Matrix3d mount_rotation(int index);

}  // namespace scen

#endif  // SCENARIO_GEN_MOUNT_TABLE_H
