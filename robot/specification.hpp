#pragma once
// Specification (IOCA, the paper's Figure 5): symbolic places ("shelf2", "customer") to poses
// in the map frame, from the domain file's positions. A place's heading is the direction in
// which the robot arrives from its home (it faces the shelf it drove to); the home's is 0.
// What the robot sees at a place is laid out along the place's face, perpendicular to the
// heading. Pure geometry on Eigen: no I/O.
#include <Eigen/Geometry>
#include <map>
#include <optional>
#include <string>

#include "inference/domain.hpp"

namespace situate {

struct PlacePose {
  double x = 0.0, y = 0.0, theta = 0.0;  // metres, radians, map frame
  // map <- place: a point given in the place's frame (x ahead, y along its face) into the map.
  Eigen::Isometry2d map_from_place() const;
};

std::optional<PlacePose> place_pose(const Domain& domain, const std::string& location);
std::map<std::string, PlacePose> place_poses(const Domain& domain);

// Where the `index`-th of `count` things seen at `place` is: spread `spacing` metres apart
// along the face, centred on the place.
PlacePose seen_pose(const PlacePose& place, std::size_t index, std::size_t count,
                    double spacing = 0.25);

}  // namespace situate
