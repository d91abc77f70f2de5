#include "pendular/walls/wall.hpp"

namespace pendular {

namespace {

std::optional<WallContactGeometry> plane_contact(const PlaneWall& w, const Vec3& x, double r,
                                                 double t) noexcept {
  const Vec3 point = w.point + w.velocity * t;
  const double height = dot(x - point, w.normal);
  WallContactGeometry c;
  c.gap = height - r;
  c.normal = -w.normal;
  const Vec3 contact_point = x - w.normal * height;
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

std::optional<WallContactGeometry> wall_contact(const WallShape& wall, const Vec3& x, double r,
                                                double t) noexcept {
  if (const auto* p = std::get_if<PlaneWall>(&wall)) return plane_contact(*p, x, r, t);
  return cylinder_contact(std::get<CylinderWall>(wall), x, r, t);
}

}  // namespace pendular
