#include "robot/specification.hpp"

#include <cmath>

namespace situate {

Eigen::Isometry2d PlacePose::map_from_place() const {
  Eigen::Isometry2d t = Eigen::Isometry2d::Identity();
  t.translate(Eigen::Vector2d(x, y));
  t.rotate(Eigen::Rotation2Dd(theta));
  return t;
}

std::optional<PlacePose> place_pose(const Domain& domain, const std::string& location) {
  const Location* l = domain.location(location);
  if (!l) return std::nullopt;
  PlacePose p{l->position.x(), l->position.y(), 0.0};
  if (const Location* home = domain.location(domain.robot.home); home && home != l) {
    const Eigen::Vector2d d = l->position - home->position;
    if (d.norm() > 1e-9) p.theta = std::atan2(d.y(), d.x());
  }
  return p;
}

std::map<std::string, PlacePose> place_poses(const Domain& domain) {
  std::map<std::string, PlacePose> out;
  for (const auto& l : domain.locations)
    if (auto p = place_pose(domain, l.id)) out.emplace(l.id, *p);
  return out;
}

PlacePose seen_pose(const PlacePose& place, std::size_t index, std::size_t count, double spacing) {
  const double along =
      (static_cast<double>(index) - (static_cast<double>(count) - 1.0) / 2.0) * spacing;
  const Eigen::Vector2d at = place.map_from_place() * Eigen::Vector2d(0.0, along);
  return {at.x(), at.y(), place.theta};
}

}  // namespace situate
