#pragma once
// A collision's result in bytes and back, bit for bit: what the processes of a shared fit send
// each other (core/byte_packing.hpp).
#include <optional>
#include <string>

#include "pendular/core/byte_packing.hpp"
#include "pendular/experiments/collision.hpp"

namespace pendular {

namespace detail {
inline void pack_optional(std::string& out, const std::optional<double>& v) {
  pack_value(out, static_cast<std::uint8_t>(v ? 1 : 0));
  pack_value(out, v.value_or(0.0));
}
inline std::optional<double> unpack_optional(ByteReader& in) {
  const bool present = in.value<std::uint8_t>() != 0;
  const auto v = in.value<double>();
  return present ? std::optional<double>{v} : std::nullopt;
}
}  // namespace detail

inline void pack_collision_result(std::string& out, const CollisionResult& r) {
  pack_text(out, r.model);
  detail::pack_optional(out, r.stokes);
  detail::pack_optional(out, r.capillary_number);
  detail::pack_optional(out, r.rebound_time);
  pack_value(out, r.outcome);
  pack_value(out, r.steps);
  for (const double v : {r.restitution, r.v1_initial, r.v1_final, r.v2_final, r.min_gap,
                         r.contact_time, r.simulated_time, r.film_touch_time, r.effective_mass,
                         r.effective_radius, r.initial_gap, r.liquid_initial, r.liquid_final})
    pack_value(out, v);
}

inline CollisionResult unpack_collision_result(ByteReader& in) {
  CollisionResult r;
  r.model = in.text();
  r.stokes = detail::unpack_optional(in);
  r.capillary_number = detail::unpack_optional(in);
  r.rebound_time = detail::unpack_optional(in);
  r.outcome = in.value<CollisionOutcome>();
  r.steps = in.value<std::uint64_t>();
  for (double* v : {&r.restitution, &r.v1_initial, &r.v1_final, &r.v2_final, &r.min_gap,
                    &r.contact_time, &r.simulated_time, &r.film_touch_time, &r.effective_mass,
                    &r.effective_radius, &r.initial_gap, &r.liquid_initial, &r.liquid_final})
    *v = in.value<double>();
  return r;
}

}  // namespace pendular
