#include "pendular/experiments/collision_spec.hpp"

#include <cmath>

#include "pendular/io/config.hpp"
#include "pendular/liquid/film.hpp"

namespace pendular {

namespace {
SphereSpec sphere_from(const Config& c, const std::string& s) {
  SphereSpec sp;
  sp.radius = c.real(s + ".radius");
  sp.material.density = c.real(s + ".density");
  sp.material.youngs_modulus = c.real(s + ".youngs_modulus");
  sp.material.poisson_ratio = c.real(s + ".poisson_ratio");
  const std::string content = s + ".liquid_content";
  sp.film_thickness = c.has_value(content)
                          ? film_thickness_from_liquid_content(sp.radius, c.real(content))
                          : c.real(s + ".film_thickness");
  if (sp.film_thickness >= sp.radius) {
    c.fail(content, "the film this liquid content makes is not thinner than the particle radius");
  }
  return sp;
}
}  // namespace

CollisionSpec collision_spec_from(const Config& c) {
  CollisionSpec spec;
  spec.case_name = c.case_name();
  spec.striker = sphere_from(c, "sphere1");
  spec.target = sphere_from(c, "sphere2");
  spec.impact_speed = c.real("sphere1.speed");
  spec.contact_law = c.text("contact.model");
  spec.restitution = c.real("contact.restitution");
  spec.characteristic_velocity = c.real("contact.characteristic_velocity");
  spec.time_step = c.real("run.time_step");
  spec.max_time = c.real("run.max_time");
  if (c.has_value("run.initial_gap")) spec.initial_gap = c.real("run.initial_gap");
  return spec;
}

}  // namespace pendular
