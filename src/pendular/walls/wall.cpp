#include "pendular/walls/wall.hpp"

#include <algorithm>
#include <cmath>
#include <variant>

#include "pendular/core/constants.hpp"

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

Vec3 TranslationProfile::displacement(double t) const noexcept {
  if (kind == Kind::oscillation) {
    const double omega = 2.0 * pi * frequency;
    return amplitude * (std::sin(omega * t + phase) - std::sin(phase));
  }
  // The integral of the piecewise-linear velocity from 0 to t (trapezoids; constant outside).
  const auto integral_to = [&](double u) {
    Vec3 x;
    double t0 = 0.0;
    Vec3 v0 = velocity(0.0);
    for (std::size_t k = 0; k < times.size() && times[k] < u; ++k) {
      if (times[k] <= t0) continue;
      x += (v0 + velocities[k]) * (0.5 * (times[k] - t0));
      t0 = times[k];
      v0 = velocities[k];
    }
    return x + (v0 + velocity(u)) * (0.5 * (u - t0));
  };
  return integral_to(t);
}

Vec3 TranslationProfile::velocity(double t) const noexcept {
  if (kind == Kind::oscillation) {
    const double omega = 2.0 * pi * frequency;
    return amplitude * (omega * std::cos(omega * t + phase));
  }
  if (times.empty()) return {};
  if (t <= times.front()) return velocities.front();
  for (std::size_t k = 1; k < times.size(); ++k) {
    if (t <= times[k]) {
      const double f = (t - times[k - 1]) / (times[k] - times[k - 1]);
      return velocities[k - 1] + (velocities[k] - velocities[k - 1]) * f;
    }
  }
  return velocities.back();
}

double TranslationProfile::max_speed() const noexcept {
  if (kind == Kind::oscillation) return norm(amplitude) * 2.0 * pi * frequency;
  double fastest = 0.0;
  for (const Vec3& v : velocities) fastest = std::max(fastest, norm(v));  // linear in between
  return fastest;
}

namespace {

/// The rotation by |w| t about w (Rodrigues), as matrix rows.
std::array<Vec3, 3> rotation_by(const Vec3& w, double t) noexcept {
  const double rate = norm(w);
  if (rate == 0.0 || t == 0.0) return {Vec3{1, 0, 0}, Vec3{0, 1, 0}, Vec3{0, 0, 1}};
  return rotation_about(w * (1.0 / rate), rate * t);
}

/// The product of two rotations given as matrix rows.
std::array<Vec3, 3> times(const std::array<Vec3, 3>& a, const std::array<Vec3, 3>& b) noexcept {
  std::array<Vec3, 3> out;
  for (std::size_t i = 0; i < 3; ++i) out[i] = rotate_back(b, a[i]);  // row i of a times b
  return out;
}

/// The mesh's rotation at time t: from t = 0 at its angular velocity, or, after a change of
/// spin, from the pose it had then.
std::array<Vec3, 3> mesh_rotation_at(const MeshWall& mesh, double t) noexcept {
  if (!mesh.spin_changed) return rotation_by(mesh.angular_velocity, t);
  return times(rotation_by(mesh.angular_velocity, t - mesh.spin_since), mesh.spin_start);
}

}  // namespace

WallContactGeometry placed_contact(const MeshWall& w, const MeshContact& c, double r) noexcept {
  const Vec3 pivot_now = w.pivot + w.offset;
  const Vec3 point = rotate(w.rotation, c.point - w.pivot) + pivot_now;
  WallContactGeometry g;
  g.gap = c.distance - r;
  g.normal = -rotate(w.rotation, c.normal);  // from the centre towards the wall
  g.wall_velocity = w.velocity + cross(w.angular_velocity, point - pivot_now);
  g.wall_spin = w.angular_velocity;
  return g;
}

namespace {

/// The mesh's contacts with the sphere, in the mesh's frame of time 0, nearest first.
const std::vector<MeshContact>& local_mesh_contacts(const MeshWall& w, const Vec3& x, double r,
                                                    double reach) noexcept {
  const Vec3 local = rotate_back(w.rotation, x - (w.pivot + w.offset)) + w.pivot;
  const double search = r + std::max(reach, 0.0);
  // One working space per thread: the wall loop runs in the engine's threads.
  thread_local MeshContactScratch scratch;
  w.grid->candidates_into(local, search, scratch.candidates);
  w.mesh->contacts_into(local, search, scratch.candidates, w.flat_angle, scratch);
  return scratch.contacts;
}

std::optional<WallContactGeometry> mesh_contact(const MeshWall& w, const Vec3& x, double r,
                                                double reach) noexcept {
  const std::vector<MeshContact>& contacts = local_mesh_contacts(w, x, r, reach);
  if (contacts.empty()) return std::nullopt;
  return placed_contact(w, contacts.front(), r);  // sorted by distance
}

}  // namespace

std::array<Vec3, 3> rotation_about(const Vec3& k, double angle) noexcept {
  const double c = std::cos(angle);
  const double s = std::sin(angle);
  const double v = 1.0 - c;
  return {Vec3{c + k.x * k.x * v, k.x * k.y * v - k.z * s, k.x * k.z * v + k.y * s},
          Vec3{k.y * k.x * v + k.z * s, c + k.y * k.y * v, k.y * k.z * v - k.x * s},
          Vec3{k.z * k.x * v - k.y * s, k.z * k.y * v + k.x * s, c + k.z * k.z * v}};
}

std::span<const MeshContact> mesh_contacts(const MeshWall& mesh, const Vec3& x, double r,
                                           double reach) noexcept {
  const std::vector<MeshContact>& contacts = local_mesh_contacts(mesh, x, r, reach);
  return {contacts.data(), std::min(contacts.size(), max_mesh_contacts)};
}

MeshWall make_mesh_wall(std::shared_ptr<const TriangleMesh> mesh) {
  MeshWall w;
  w.grid = std::make_shared<const TriangleGrid>(*mesh);
  Vec3 lo = mesh->vertices().front();
  Vec3 hi = lo;
  for (const Vec3& v : mesh->vertices()) {
    lo = {std::min(lo.x, v.x), std::min(lo.y, v.y), std::min(lo.z, v.z)};
    hi = {std::max(hi.x, v.x), std::max(hi.y, v.y), std::max(hi.z, v.z)};
  }
  w.box_lo = lo;
  w.box_hi = hi;
  w.mesh = std::move(mesh);
  return w;
}

Vec3 displacement_at(const Wall& wall, double t) noexcept {
  if (wall.translation) return wall.translation->displacement(t);
  if (const auto* plane = std::get_if<PlaneWall>(&wall.shape)) return plane->velocity * t;
  if (const auto* cylinder = std::get_if<CylinderWall>(&wall.shape)) return cylinder->velocity * t;
  if (const auto* mesh = std::get_if<MeshWall>(&wall.shape)) return mesh->velocity * t;
  return {};
}

void shift(WallShape& wall, const Vec3& by) noexcept {
  if (auto* plane = std::get_if<PlaneWall>(&wall)) {
    plane->point += by;
    plane->hole_center += by;
  } else if (auto* cylinder = std::get_if<CylinderWall>(&wall)) {
    cylinder->axis_point += by;
  } else if (auto* mesh = std::get_if<MeshWall>(&wall)) {
    mesh->offset += by;
  }
}

void change_motion(Wall& w, const WallMotion& motion, double since) noexcept {
  // A point p(t) = p0 + d(t) continues as p0' + v' t with p0' = p0 + d(since) - v' since.
  if (motion.velocity) {
    shift(w.shape, displacement_at(w, since) - *motion.velocity * since);
    w.translation = nullptr;
  }
  if (auto* plane = std::get_if<PlaneWall>(&w.shape)) {
    if (motion.velocity) plane->velocity = *motion.velocity;
    if (motion.plane_spin) plane->angular_velocity = *motion.plane_spin;
  } else if (auto* cylinder = std::get_if<CylinderWall>(&w.shape)) {
    if (motion.velocity) cylinder->velocity = *motion.velocity;
    if (motion.cylinder_spin) cylinder->angular_velocity = *motion.cylinder_spin;
  } else if (auto* mesh = std::get_if<MeshWall>(&w.shape)) {
    if (motion.velocity) mesh->velocity = *motion.velocity;
    if (motion.mesh_spin) {
      // The turn continues from the pose at `since`.
      mesh->spin_start = mesh_rotation_at(*mesh, since);
      mesh->spin_since = since;
      mesh->spin_changed = true;
      mesh->angular_velocity = *motion.mesh_spin;
    }
  }
}

void start_motion_at(Wall& wall, double since) noexcept {
  shift(wall.shape, -displacement_at(wall, since));
  auto* mesh = std::get_if<MeshWall>(&wall.shape);
  if (mesh != nullptr && norm(mesh->angular_velocity) > 0.0) {
    mesh->spin_start = {Vec3{1, 0, 0}, Vec3{0, 1, 0}, Vec3{0, 0, 1}};
    mesh->spin_since = since;
    mesh->spin_changed = true;
  }
}

WallShape shape_at(const Wall& wall, double t) noexcept {
  WallShape now = wall.shape;
  if (auto* plane = std::get_if<PlaneWall>(&now)) {
    if (wall.translation) {
      const Vec3 d = wall.translation->displacement(t);
      plane->point += d;
      plane->hole_center += d;
      plane->velocity = wall.translation->velocity(t);
    } else {
      plane->point = plane->point + plane->velocity * t;
      plane->hole_center = plane->hole_center + plane->velocity * t;
    }
  } else if (auto* cylinder = std::get_if<CylinderWall>(&now)) {
    if (wall.translation) {
      cylinder->axis_point += wall.translation->displacement(t);
      cylinder->velocity = wall.translation->velocity(t);
    } else {
      cylinder->axis_point = cylinder->axis_point + cylinder->velocity * t;
    }
  } else if (auto* mesh = std::get_if<MeshWall>(&now)) {
    if (wall.translation) {
      mesh->offset += wall.translation->displacement(t);
      mesh->velocity = wall.translation->velocity(t);
    } else {
      mesh->offset = mesh->offset + mesh->velocity * t;
    }
    mesh->rotation = mesh_rotation_at(*mesh, t);
    mesh->rotated = mesh->spin_changed || mesh->angular_velocity.x != 0.0 ||
                    mesh->angular_velocity.y != 0.0 || mesh->angular_velocity.z != 0.0;
  }
  return now;
}

double largest_surface_speed(const Wall& wall, double lever) noexcept {
  if (const auto* c = std::get_if<CylinderWall>(&wall.shape)) {
    const double translation = wall.translation ? wall.translation->max_speed() : norm(c->velocity);
    return translation + std::abs(c->angular_velocity) * std::max(c->radius, lever);
  }
  if (const auto* m = std::get_if<MeshWall>(&wall.shape)) {
    const double translation = wall.translation ? wall.translation->max_speed() : norm(m->velocity);
    double arm = 0.0;  // to the bounding box's farthest corner
    for (const double cx : {m->box_lo.x, m->box_hi.x})
      for (const double cy : {m->box_lo.y, m->box_hi.y})
        for (const double cz : {m->box_lo.z, m->box_hi.z})
          arm = std::max(arm, norm(Vec3{cx, cy, cz} - m->pivot));
    return translation + norm(m->angular_velocity) * std::max(arm, lever);
  }
  const auto* p = std::get_if<PlaneWall>(&wall.shape);
  if (p == nullptr) return 0.0;
  const double translation = wall.translation ? wall.translation->max_speed() : norm(p->velocity);
  return translation + norm(p->angular_velocity) * lever;
}

std::optional<WallContactGeometry> wall_contact(const WallShape& wall, const Vec3& x, double r,
                                                double t, double reach) noexcept {
  if (const auto* p = std::get_if<PlaneWall>(&wall)) return plane_contact(*p, x, r, t);
  if (const auto* m = std::get_if<MeshWall>(&wall)) return mesh_contact(*m, x, r, reach);
  return cylinder_contact(*std::get_if<CylinderWall>(&wall), x, r, t);
}

Vec3 load_reference_point(const WallShape& shape) noexcept {
  if (const auto* plane = std::get_if<PlaneWall>(&shape)) return plane->point;
  if (const auto* cylinder = std::get_if<CylinderWall>(&shape)) return cylinder->axis_point;
  const auto* mesh = std::get_if<MeshWall>(&shape);
  return mesh->pivot + mesh->offset;
}

double drive_power(const WallShape& shape, const WallLoad& load) noexcept {
  Vec3 velocity;
  Vec3 spin;
  if (const auto* plane = std::get_if<PlaneWall>(&shape)) {
    velocity = plane->velocity;
    spin = plane->angular_velocity;
  } else if (const auto* cylinder = std::get_if<CylinderWall>(&shape)) {
    velocity = cylinder->velocity;
    spin = cylinder->axis * cylinder->angular_velocity;
  } else if (const auto* mesh = std::get_if<MeshWall>(&shape)) {
    velocity = mesh->velocity;
    spin = mesh->angular_velocity;
  }
  return -(dot(load.force, velocity) + dot(load.torque, spin));
}

}  // namespace pendular
