#pragma once
// Walls: infinite planes and cylinders that move (translate) and rotate (about their own normal
// or axis), touching particles through the dry contact law, Mindlin friction and rolling
// resistance, and through the wet pair model (liquid/wall_liquid.hpp). A wall acts as a sphere of
// infinite radius and mass: r_eff = r, m_eff = m.
// A plane may have a circular hole (a silo's orifice): it is then a plate of zero thickness,
// touched on either face, and a particle over the hole touches the nearest point of the rim.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <variant>
#include <vector>

#include "pendular/contact/material.hpp"
#include "pendular/core/vec3.hpp"
#include "pendular/walls/triangle_grid.hpp"
#include "pendular/walls/triangle_mesh.hpp"

namespace pendular {

struct PlaneWall {
  Vec3 point;             ///< m, a point of the plane at t = 0
  Vec3 normal{0, 0, 1};   ///< unit, pointing to the side where the particles are
  Vec3 velocity;          ///< m/s, translation of the plane
  Vec3 angular_velocity;  ///< rad/s, spin of the surface about `point` (a turntable); the plane
                          ///< itself stays put, only its surface velocity changes
  /// m, radius of a circular hole (0: none). With a hole the plane is a thin plate touched on
  /// both faces (side of the particle's centre); over the hole a particle touches the rim
  /// circle at its nearest point (an edge contact, r_eff = r as for the face).
  double hole_radius = 0.0;
  Vec3 hole_center;  ///< m, the hole's centre at t = 0 (on the plane; moves with it)
};

struct CylinderWall {
  Vec3 axis_point;                ///< m, a point of the axis at t = 0
  Vec3 axis{0, 0, 1};             ///< unit axis direction
  double radius = 0.0;            ///< m
  bool inside = true;             ///< particles inside (a drum, a silo) or outside (a post)
  double angular_velocity = 0.0;  ///< rad/s about `axis` (right-handed): a rotating drum
  Vec3 velocity;                  ///< m/s, translation of the cylinder
};

/// A triangulated surface (an STL file, walls/stl_file.hpp) that translates and rotates as a
/// rigid body. Its mesh and search grid stay in the frame of time 0; a particle is taken into
/// that frame, so motion never rebuilds them. A particle feels each of its contacts with the
/// mesh (walls/triangle_mesh.hpp: one per touched point, one per gently curved surface): one on
/// a floor or a drum's facets, one per face in a sharp internal corner.
struct MeshWall {
  std::shared_ptr<const TriangleMesh> mesh;  ///< vertices where they are at t = 0
  std::shared_ptr<const TriangleGrid> grid;  ///< of `mesh`
  Vec3 velocity;                             ///< m/s, translation
  Vec3 angular_velocity;                     ///< rad/s, about `pivot` (moving with the mesh)
  Vec3 pivot;                                ///< m, at t = 0
  double flat_angle = TriangleMesh::default_flat_angle;  ///< rad
  /// The pose (shape_at): a mesh point q is at rotation (q − pivot) + pivot + offset.
  Vec3 offset;
  std::array<Vec3, 3> rotation{Vec3{1, 0, 0}, Vec3{0, 1, 0}, Vec3{0, 0, 1}};
  /// `rotation` is not the identity (a shape placed at its time, shape_at): the particle is then
  /// turned into the mesh's frame.
  bool rotated = false;
  /// A spin that changed during the run (change_motion) turns on from the pose it had then:
  /// rotation(t) = R(angular_velocity, t − spin_since) · spin_start.
  double spin_since = 0.0;  ///< s
  std::array<Vec3, 3> spin_start{Vec3{1, 0, 0}, Vec3{0, 1, 0}, Vec3{0, 0, 1}};
  bool spin_changed = false;
  /// m, the mesh's bounding box in its frame of time 0: the distance to it bounds the distance
  /// to the mesh from below (exactly, for a flat floor), so that most particles of a bed skip
  /// the mesh after one rotation and a box test.
  Vec3 box_lo;
  Vec3 box_hi;
};

/// The rotation by `angle` (rad) about the unit `axis` (Rodrigues), as matrix rows.
std::array<Vec3, 3> rotation_about(const Vec3& axis, double angle) noexcept;

/// The matrix (rows) times v.
inline Vec3 rotate(const std::array<Vec3, 3>& rows, const Vec3& v) noexcept {
  return {dot(rows[0], v), dot(rows[1], v), dot(rows[2], v)};
}

/// The transpose's product: the inverse rotation.
inline Vec3 rotate_back(const std::array<Vec3, 3>& rows, const Vec3& v) noexcept {
  return rows[0] * v.x + rows[1] * v.y + rows[2] * v.z;
}

/// A mesh wall of `mesh` (its grid and bounding sphere built here), at rest.
MeshWall make_mesh_wall(std::shared_ptr<const TriangleMesh> mesh);

using WallShape = std::variant<PlaneWall, CylinderWall, MeshWall>;

/// A translation that varies in time, in place of a wall's constant `velocity` (LIGGGHTS'
/// `fix move`): a piecewise-linear velocity through (time, velocity) points, constant before
/// the first and after the last (a ramp, a stop, a reversal), or a sinusoidal oscillation about
/// the wall's given position (a vibrated floor, a shaker).
struct TranslationProfile {
  enum class Kind { table, oscillation };
  Kind kind = Kind::table;
  std::vector<double> times;     ///< s, increasing (table)
  std::vector<Vec3> velocities;  ///< m/s at `times` (table)
  Vec3 amplitude;                ///< m (oscillation): x(t) = A sin(2 pi f t + phi) - A sin(phi)
  double frequency = 0.0;        ///< Hz
  double phase = 0.0;            ///< rad

  /// Displacement from the given position at time t (m); zero at t = 0.
  [[nodiscard]] Vec3 displacement(double t) const noexcept;
  [[nodiscard]] Vec3 velocity(double t) const noexcept;
  /// The largest speed it reaches (m/s), for the time-step check and the run's guard.
  [[nodiscard]] double max_speed() const noexcept;
};

struct Wall {
  std::string name;  ///< for messages and outputs: "wall[0]" or the user's name
  WallShape shape;
  Material material;         ///< the wall's solid (E, nu; density unused)
  double restitution = 0.5;  ///< dry restitution against the particles
  double friction = 0.0;
  double rolling_friction = 0.0;
  /// m, thickness of the wall's own liquid film (0: a dry wall, wet only through the particle's
  /// film); the wall is an unbounded reservoir, see liquid/wall_liquid.hpp
  double film_thickness = 0.0;
  /// false: the liquid never acts on this wall (a non-wetting, e.g. PTFE-lined, surface): no
  /// bridges, no lubrication, only the solid contact, whatever the pair model.
  bool wettable = true;
  /// Set: the wall translates by it (its shape's `velocity` is zero); null: at `velocity`.
  std::shared_ptr<const TranslationProfile> translation;
  /// The force and torque the particles exert on it go into the run's series (a mesh's by
  /// default: a mixer's torque and power).
  bool report_load = false;
};

/// What the particles exert on a wall in one force evaluation: the force, and the torque about
/// the wall's load_reference_point.
struct WallLoad {
  Vec3 force;   ///< N
  Vec3 torque;  ///< N m
};

/// The point a wall's torque is taken about, for a shape placed at its time (shape_at): a mesh's
/// pivot (where its pose puts it), a cylinder's axis point, a plane's point.
Vec3 load_reference_point(const WallShape& shape) noexcept;

/// The power (W) the wall's drive delivers to the particles against `load`: -(F.v + T.w), with
/// v the velocity of the reference point and w the wall's angular velocity (a plane's surface
/// spin, a cylinder's spin about its axis), for a shape placed at its time.
double drive_power(const WallShape& shape, const WallLoad& load) noexcept;

/// A new motion for a wall from some time on (a stage of a run); what is not given is kept.
struct WallMotion {
  std::optional<Vec3> velocity;         ///< m/s, translation (planes and cylinders)
  std::optional<Vec3> plane_spin;       ///< rad/s, a plane's surface spin about its point
  std::optional<double> cylinder_spin;  ///< rad/s, a cylinder's spin about its axis
  std::optional<Vec3> mesh_spin;        ///< rad/s, a mesh's angular velocity about its pivot
};

/// How far the wall has moved by time t from its given position (m): its translation profile's
/// displacement, or velocity x t.
Vec3 displacement_at(const Wall& wall, double t) noexcept;

/// Moves the wall's points (a plane's point and hole centre, a cylinder's axis point) by `by`.
void shift(WallShape& wall, const Vec3& by) noexcept;

/// Gives the wall `motion` from time `since` (s) on. The wall's points are re-based so that
/// its position is continuous at `since`: x(t) = x(since) + v_new (t - since); a new velocity
/// ends a translation profile.
void change_motion(Wall& wall, const WallMotion& motion, double since) noexcept;

/// A wall added at time `since` (a stage's): its motion counts from then, so that it is where
/// and as it is given at `since` (a translation profile keeps the run's clock).
void start_motion_at(Wall& wall, double since) noexcept;

/// The wall's shape at time t as a shape to evaluate at time 0: its points where they are at t,
/// its velocity the one at t. For a wall at constant velocity the points are computed exactly
/// as the functions below compute them at t, so either way gives the same bits.
WallShape shape_at(const Wall& wall, double t) noexcept;

/// The fastest its surface moves (m/s) within `lever` of its axis or point.
double largest_surface_speed(const Wall& wall, double lever) noexcept;

/// Where a particle meets a wall at time t.
struct WallContactGeometry {
  double gap = 0.0;    ///< surface separation (negative in overlap), m
  Vec3 normal;         ///< unit, from the particle's centre towards the wall
  Vec3 wall_velocity;  ///< velocity of the wall's surface at the contact point, m/s
  Vec3 wall_spin;      ///< angular velocity of the wall, rad/s (rolling resistance)
};

/// Distance and contact frame of a sphere (centre x, radius r) and the wall at time t; nullopt
/// when the centre is on the axis of a cylinder (no defined normal), or, for a mesh, when no
/// point of it lies within the gap `reach` (the other shapes answer whatever the distance). A
/// mesh answers its nearest contact.
std::optional<WallContactGeometry> wall_contact(const WallShape& wall, const Vec3& x, double r,
                                                double t, double reach = 0.0) noexcept;

/// The most contacts one particle has with one mesh: the faces of a sharp internal corner (a
/// box's corner has three), each at least flat_angle apart from the others. A sphere in a pit
/// of more faces keeps its nearest ones.
inline constexpr std::size_t max_mesh_contacts = 6;

/// Every contact of the sphere (centre x, radius r) with the mesh (placed at its time) within
/// the gap `reach`, nearest first (the first is wall_contact's), at most max_mesh_contacts, in
/// the mesh's frame of time 0 (placed_contact places one). They live in the calling thread's
/// working space, valid until its next mesh query.
std::span<const MeshContact> mesh_contacts(const MeshWall& mesh, const Vec3& x, double r,
                                           double reach) noexcept;

/// A contact of mesh_contacts where the mesh is placed.
WallContactGeometry placed_contact(const MeshWall& mesh, const MeshContact& contact,
                                   double r) noexcept;

/// The plane's point at time t (it translates with `velocity`).
inline Vec3 plane_point_at(const PlaneWall& plane, double t) noexcept {
  return plane.point + plane.velocity * t;
}

/// Signed distance of x from the plane through `point` with unit `normal`.
inline double plane_height(const Vec3& point, const Vec3& normal, const Vec3& x) noexcept {
  return dot(x - point, normal);
}

/// How far x lies outside the box [lo, hi], per axis: zero inside.
inline Vec3 box_excess(const Vec3& lo, const Vec3& hi, const Vec3& x) noexcept {
  // Nested max, not an initializer list: the screening loop over a block then vectorises.
  return {std::max(std::max(lo.x - x.x, x.x - hi.x), 0.0),
          std::max(std::max(lo.y - x.y, x.y - hi.y), 0.0),
          std::max(std::max(lo.z - x.z, x.z - hi.z), 0.0)};
}

/// How far x lies outside a mesh's bounding box (placed at its time, shape_at), per axis, taken in
/// the mesh's frame of time 0: zero inside.
inline Vec3 mesh_box_excess(const MeshWall& mesh, const Vec3& x) noexcept {
  // A mesh that does not turn has the identity for its rotation, whose product is d itself to
  // the bit (1 d + 0 + 0): skipped, the screen of a static floor costs a plane's.
  const Vec3 d = x - (mesh.pivot + mesh.offset);
  const Vec3 local = (mesh.rotated ? rotate_back(mesh.rotation, d) : d) + mesh.pivot;
  return box_excess(mesh.box_lo, mesh.box_hi, local);
}

/// wall_gap_lower_bound of a mesh placed at its time: the distance to its bounding box.
inline double mesh_gap_lower_bound(const MeshWall& mesh, const Vec3& x, double r) noexcept {
  return norm(mesh_box_excess(mesh, x)) - r;
}

/// A sphere of radius r whose centre lies `excess` outside a box (box_excess) is beyond `reach`
/// of it by a margin far above the rounding of mesh_beyond's exact test: no square root, no
/// branch (a screen's block of particles vectorises).
inline bool clearly_beyond(const Vec3& excess, double r, double reach) noexcept {
  const double need = r + reach;
  return dot(excess, excess) >= need * need * (1.0 + 1e-9);
}

/// clearly_beyond the box [lo, hi] for the sphere (x, r).
inline bool box_clearly_beyond(const Vec3& lo, const Vec3& hi, const Vec3& x, double r,
                               double reach) noexcept {
  return clearly_beyond(box_excess(lo, hi, x), r, reach);
}

/// clearly_beyond the mesh's bounding box, taken in its frame.
inline bool mesh_clearly_beyond(const MeshWall& mesh, const Vec3& x, double r,
                                double reach) noexcept {
  return clearly_beyond(mesh_box_excess(mesh, x), r, reach);
}

/// mesh_gap_lower_bound(mesh, x, r) >= reach, to the bit, with the square root taken only for a
/// particle near the bound (a screen asks it of every particle of a bed in every step).
inline bool mesh_beyond(const MeshWall& mesh, const Vec3& x, double r, double reach) noexcept {
  const Vec3 e = mesh_box_excess(mesh, x);
  return clearly_beyond(e, r, reach) || norm(e) - r >= reach;
}

/// A lower bound of wall_contact(wall, x, r, t)->gap, cheap enough for every particle in every
/// step: a wall is skipped when even the bound is beyond its reach. Exact for a plate without a
/// hole; over a hole the nearest rim point is farther than the plane. Cylinders: -infinity
/// (always computed in full).
inline double wall_gap_lower_bound(const WallShape& wall, const Vec3& x, double r,
                                   double t) noexcept {
  if (const auto* plane = std::get_if<PlaneWall>(&wall)) {
    const double height = plane_height(plane_point_at(*plane, t), plane->normal, x);
    return (plane->hole_radius > 0.0 ? std::abs(height) : height) - r;
  }
  if (const auto* mesh = std::get_if<MeshWall>(&wall)) return mesh_gap_lower_bound(*mesh, x, r);
  return -std::numeric_limits<double>::infinity();
}

}  // namespace pendular
