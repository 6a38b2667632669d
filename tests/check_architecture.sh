#!/usr/bin/env bash
# Module boundaries that the design fixes: infer/ and render/ never include sim/; Embree, assimp and
# OSMesa each live behind one file of the product, and so does ROS 1's rosbag; headers compile on their own.
set -u
root="$1"
cd "$root" || exit 2
status=0
fail() { echo "architecture: $*"; status=1; }

hits=$(grep -rln '#include "sim/' infer 2>/dev/null)
[ -z "$hits" ] || fail "infer/ includes sim/: $hits"
# render/ draws what is on disk: it never includes the simulator either.
hits=$(grep -rln '#include "sim/' render 2>/dev/null)
[ -z "$hits" ] || fail "render/ includes sim/: $hits"

only() {  # only <pattern> <allowed file>
  local found
  found=$(grep -rlE "$1" core sim infer render app 2>/dev/null | grep -v -x "$2")
  [ -z "$found" ] || fail "'$1' outside $2: $found"
}
only '#include <embree3/' sim/geometry/ray_caster.cpp
only '#include <assimp/' sim/geometry/mesh_loader.cpp
only '#include <GL/osmesa.h>' render/gl/osmesa_context.cpp
# ROS 1 (rosbag and its message, tf and logging headers) lives behind app/rosbag_io.hpp.
only '#include <(rosbag|ros|sensor_msgs|geometry_msgs|tf2_msgs|std_msgs|console_bridge)/' app/rosbag_io.cpp

# Includes are rooted at the repository: no relative includes.
rel=$(grep -rnE '#include "\.\./' core sim infer render app 2>/dev/null)
[ -z "$rel" ] || fail "relative includes: $rel"
exit $status
