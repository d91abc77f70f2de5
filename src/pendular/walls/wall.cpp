#include "pendular/walls/wall.hpp"

#include <cmath>

namespace pendular {

namespace {

std::optional<WallContactGeometry> plane_contact(const PlaneWall& w, const Vec3& x, double r,
                                                 double t) noexcept {
  const Vec3 point = w.point + w.velocity * t;
  const double height = dot(x - point, w.normal);
  WallContactGeometry c;
  c.gap = height - r;
  c.normal = -w.normal;
  Vec3 contact_point = x - w.normal * height;
  if (w.hole_radius > 0.0) {
    // The nearest point of the plate: the foot of the perpendicular outside the hole, the
    // nearest rim point over it; continuous across the rim, so nothing snags there.
    const Vec3 centre = w.hole_center + w.velocity * t;
    const Vec3 radial = contact_point - centre;
    const double rho = norm(radial);
    if (rho >= w.hole_radius) {
      c.gap = std::abs(height) - r;
      if (height < 0.0) c.normal = w.normal;
    } else {
      if (rho == 0.0 && height == 0.0) return std::nullopt;  // centred in the hole's plane
      // On the hole's axis every rim point is nearest; their pull sums to the axial direction.
      contact_point = rho > 0.0 ? centre + radial * (w.hole_radius / rho) : x - w.normal * height;
      const Vec3 to_rim = contact_point - x;
      const double distance = rho > 0.0 ? norm(to_rim) : std::hypot(height, w.hole_radius);
      c.gap = distance - r;
      c.normal = rho > 0.0 ? to_rim * (1.0 / distance) : w.normal * (height > 0.0 ? -1.0 : 1.0);
    }
  }
  c.wall_velocity = w.velocity + cross(w.angular_velocity, contact_point - point);
  c.wall_spin = w.angular_velocity;
  return c;
}

std::optional<WallContactGeometry> cylinder_contact(const CylinderWall& w, const Vec3& x, double r,
                                                    double t) noexcept {
  const Vec3 origin = w.axis_point + w.velocity * t;
  const Vec3 rel = x - origin;
  const Vec3 radial = rel - w.axis * dot(rel, w.axis);
  const double distance = norm(radial);
  if (distance == 0.0) return std::nullopt;
  const Vec3 outward = radial * (1.0 / distance);
  WallContactGeometry c;
  if (w.inside) {
    c.gap = w.radius - distance - r;
    c.normal = outward;
  } else {
    c.gap = distance - w.radius - r;
    c.normal = -outward;
  }
  const Vec3 spin = w.axis * w.angular_velocity;
  const Vec3 contact_point_radial = outward * w.radius;
  c.wall_velocity = w.velocity + cross(spin, contact_point_radial);
  c.wall_spin = spin;
  return c;
}

}  // namespace

void change_motion(WallShape& wall, const WallMotion& motion, double since) noexcept {
  // A point p(t) = p0 + v t continues as p0' + v' t with p0' = p0 + (v - v') since.
  if (auto* plane = std::get_if<PlaneWall>(&wall)) {
    if (motion.velocity) {
      const Vec3 shift = (plane->velocity - *motion.velocity) * since;
      plane->point += shift;
      plane->hole_center += shift;
      plane->velocity = *motion.velocity;
    }
    if (motion.plane_spin) plane->angular_velocity = *motion.plane_spin;
    return;
  }
  auto* cylinder = std::get_if<CylinderWall>(&wall);
  if (cylinder == nullptr) return;
  if (motion.velocity) {
    cylinder->axis_point += (cylinder->velocity - *motion.velocity) * since;
    cylinder->velocity = *motion.velocity;
  }
  if (motion.cylinder_spin) cylinder->angular_velocity = *motion.cylinder_spin;
}

std::optional<WallContactGeometry> wall_contact(const WallShape& wall, const Vec3& x, double r,
                                                double t) noexcept {
  if (const auto* p = std::get_if<PlaneWall>(&wall)) return plane_contact(*p, x, r, t);
  return cylinder_contact(std::get<CylinderWall>(wall), x, r, t);
}

}  // namespace pendular
