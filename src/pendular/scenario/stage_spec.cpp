#include "pendular/scenario/stage_spec.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "pendular/core/error.hpp"
#include "pendular/io/toml_reader.hpp"
#include "pendular/scenario/scenario_tables.hpp"

namespace pendular {

namespace {

constexpr double inf = std::numeric_limits<double>::infinity();

std::size_t wall_named(const std::vector<Wall>& walls, const std::string& name) {
  const auto it =
      std::find_if(walls.begin(), walls.end(), [&](const Wall& w) { return w.name == name; });
  return it == walls.end() ? walls.size() : static_cast<std::size_t>(it - walls.begin());
}

std::string wall_names(const std::vector<Wall>& walls) {
  std::string names;
  for (const Wall& w : walls) names += (names.empty() ? "'" : ", '") + w.name + "'";
  return names.empty() ? "none" : names;
}

/// "table.key=value" assignments of a stage's [model], [liquid] or [contact] table, as --set
/// gives them to the option table.
void flatten(const toml::table& table, const std::string& prefix,
             std::vector<std::pair<std::string, const toml::node*>>& out) {
  for (const auto& [key, node] : table) {
    const std::string name = prefix + "." + std::string{key.str()};
    if (const auto* sub = node.as_table()) {
      flatten(*sub, name, out);
    } else {
      out.emplace_back(name, &node);
    }
  }
}

/// The option table's message for a stage's key without its "--set KEY=VALUE: error: key
/// 'KEY': " lead (the stage's own names the key and where it is).
std::string option_problem(std::string_view message, const std::string& key) {
  const std::size_t error = message.find("error: ");
  if (error != std::string_view::npos) message.remove_prefix(error + 7);
  const std::string lead = "key '" + key + "': ";
  if (!key.empty() && message.starts_with(lead)) message.remove_prefix(lead.size());
  return std::string{message};
}

WallMotion read_motion(TomlTableReader& r, const Wall& wall) {
  WallMotion m;
  if (r.has("velocity")) m.velocity = r.vec3("velocity", std::nullopt, "m/s");
  r.note("angular_velocity", "vector", "-",
         "rad/s: [x, y, z] for a plane's surface spin or a mesh's rotation about its pivot, a "
         "number for a cylinder's spin about its axis");
  if (std::holds_alternative<PlaneWall>(wall.shape)) {
    if (r.has("angular_velocity"))
      m.plane_spin = r.vec3("angular_velocity", std::nullopt, "rad/s (a plane's surface spin)");
  } else if (std::holds_alternative<MeshWall>(wall.shape)) {
    if (r.has("angular_velocity")) {
      m.mesh_spin =
          r.vec3("angular_velocity", std::nullopt, "rad/s (a mesh's rotation about its pivot)");
    }
  } else if (r.has("angular_velocity")) {
    m.cylinder_spin = r.real("angular_velocity", std::nullopt, {-inf, inf, false, false},
                             "rad/s (about the cylinder's axis)");
  }
  if (!m.velocity && !m.plane_spin && !m.cylinder_spin && !m.mesh_spin)
    r.fail("velocity", "a [[stage.move]] needs velocity or angular_velocity");
  return m;
}

}  // namespace

void read_stages(const toml::table& root, const std::string& file, const Config& models,
                 ScenarioSpec& s) {
  const toml::node* node = root.get("stage");
  if (node == nullptr) return;
  TomlTableReader top(&root, file, "");
  const auto* array = node->as_array();
  if (array == nullptr || !array->is_array_of_tables() || array->empty())
    top.fail("stage", "expected [[stage]] tables");
  const std::filesystem::path base = std::filesystem::path(file).parent_path();
  for (std::size_t a = 0; a < s.walls.size(); ++a) {
    for (std::size_t b = a + 1; b < s.walls.size(); ++b) {
      if (s.walls[a].name == s.walls[b].name) {
        top.fail("wall", fmt::format("two walls are named '{}': a scenario with stages names "
                                     "each wall once (a stage refers to walls by name)",
                                     s.walls[a].name));
      }
    }
  }
  std::vector<Wall> walls = s.walls;
  Vec3 gravity = s.gravity;
  Config stage_models = models;
  ModelSelection selection = s.models;
  const HistoryLayout layout =
      std::visit([](const auto& m) { return m.history_layout(); }, make_pair_model(s.models));
  std::uint64_t first = s.steps;
  std::size_t group_seed_index = s.groups.size();
  for (std::size_t k = 0; k < array->size(); ++k) {
    const toml::table& table = *array->get(k)->as_table();
    const std::string path = fmt::format("stage[{}]", k);
    TomlTableReader r(&table, file, path);
    StageSpec st;
    st.where = toml_location(table.source(), file);
    st.name = r.text("name", path);
    if (r.has("steps") == r.has("duration"))
      r.fail(r.has("steps") ? "duration" : "steps", "give exactly one of steps and duration");
    if (r.has("steps")) {
      st.steps = static_cast<std::uint64_t>(r.integer("steps", std::nullopt, {1.0, 1e15}));
    } else {
      const double duration = r.real("duration", std::nullopt, {0.0, inf, false, true}, "s");
      const double steps = std::ceil(duration / s.time_step - 1e-9);
      if (!(steps <= 1e15)) {
        r.fail("duration", fmt::format("{:g} s at a time step of {:g} s is {:.3g} steps; at most "
                                       "1e15 steps",
                                       duration, s.time_step, steps));
      }
      st.steps = static_cast<std::uint64_t>(std::max(1.0, steps));
    }
    st.first_step = first;
    if (first + st.steps > 1'000'000'000'000'000ULL)
      r.fail("steps", "the stages together exceed 1e15 steps");
    first += st.steps;
    const double since = static_cast<double>(st.first_step) * s.time_step;

    if (r.has("remove_walls")) {
      for (const std::string& name : r.string_list("remove_walls", "wall names")) {
        const std::size_t w = wall_named(walls, name);
        if (w == walls.size()) {
          r.fail("remove_walls", fmt::format("no wall '{}' is there at this stage's start", name),
                 fmt::format("one of {}", wall_names(walls)));
        }
        walls.erase(walls.begin() + static_cast<std::ptrdiff_t>(w));
        st.removed_walls.push_back(name);
      }
    }
    const std::vector<const toml::table*> moves = r.tables("move");
    for (std::size_t m = 0; m < moves.size(); ++m) {
      TomlTableReader mr(moves[m], file, fmt::format("{}.move[{}]", path, m));
      const std::string name = mr.text("wall", std::nullopt);
      const std::size_t w = wall_named(walls, name);
      if (w == walls.size()) {
        mr.fail("wall", fmt::format("no wall '{}' is there at this stage's start", name),
                fmt::format("one of {}", wall_names(walls)));
      }
      const WallMotion motion = read_motion(mr, walls[w]);
      mr.finish();
      change_motion(walls[w], motion, since);
      st.motions.push_back({name, motion});
    }
    const std::vector<const toml::table*> added = r.tables("wall");
    for (std::size_t w = 0; w < added.size(); ++w) {
      TomlTableReader wr(added[w], file, fmt::format("{}.wall[{}]", path, w));
      const bool named = wr.has("name");
      Wall wall = read_wall(wr, walls.size(), s);
      if (!named) wall.name = fmt::format("{}.wall[{}]", path, w);
      if (wall_named(walls, wall.name) != walls.size()) {
        wr.fail("name", fmt::format("a wall named '{}' is already there", wall.name),
                "a name no other wall has");
      }
      start_motion_at(wall, since);
      walls.push_back(wall);
      st.added_walls.push_back(wall);
    }
    if (r.has("gravity")) gravity = *(st.gravity = r.vec3("gravity", std::nullopt, "m/s^2"));

    std::vector<std::pair<std::string, const toml::node*>> assignments;
    for (const char* name : {"contact", "model", "liquid"}) {
      r.note(name, "table", "-",
             fmt::format("the keys of [{}]: parameters, not the parts that set the pair history",
                         name));
      if (const toml::node* t = r.take(name)) {
        if (t->as_table() == nullptr)
          r.fail(name, fmt::format("expected a [stage.{}] table", name));
        flatten(*t->as_table(), name, assignments);
      }
    }
    if (!assignments.empty()) {
      for (const auto& [key, value] : assignments) {
        const std::string where = toml_location(value->source(), file);
        if (key == "contact.restitution") {
          throw InputError(fmt::format(
              "{}: error: key '{}.contact.restitution': the restitution is the particles' "
              "material property and stays for the whole run; a stage may change the model's "
              "other parameters",
              where, path));
        }
        try {
          stage_models.apply_override(key + "=" + toml_value_text(*value));
        } catch (const InputError& e) {
          throw InputError(fmt::format("{}: error: key '{}.{}': {}", where, path, key,
                                       option_problem(e.what(), key)));
        }
      }
      try {
        stage_models.validate();
        selection = model_selection_from(stage_models);
      } catch (const InputError& e) {
        throw InputError(fmt::format("{}: error: in the model tables of {}: {}", st.where, path,
                                     option_problem(e.what(), "")));
      }
      const HistoryLayout next =
          std::visit([](const auto& m) { return m.history_layout(); }, make_pair_model(selection));
      if (next.names() != layout.names()) {
        throw InputError(fmt::format(
            "{}: error: key '{}.model': the pair model {} keeps the pair history [{}] where the "
            "run's "
            "model {} keeps [{}]; a stage may change a model's parameters, not the parts that "
            "decide what a pair remembers",
            st.where, path, selection.label(), next.names(), s.models.label(), layout.names()));
      }
      st.models = selection;
    }

    const std::vector<const toml::table*> deletions = r.tables("delete");
    for (std::size_t d = 0; d < deletions.size(); ++d) {
      TomlTableReader dr(deletions[d], file, fmt::format("{}.delete[{}]", path, d));
      st.deletions.push_back(read_region(dr));
      dr.finish();
    }
    const std::vector<const toml::table*> groups = r.tables("insert");
    for (std::size_t g = 0; g < groups.size(); ++g) {
      TomlTableReader gr(groups[g], file, fmt::format("{}.insert[{}]", path, g));
      st.groups.push_back(read_group(gr, base, group_seed_index++, s));
      st.groups.back().label = fmt::format("{}.insert[{}]", path, g);
      gr.finish();
    }
    if (const toml::node* out = r.take("output")) {
      if (out->as_table() == nullptr) r.fail("output", "expected a [stage.output] table");
      TomlTableReader o(out->as_table(), file, path + ".output");
      const Range non_negative{0.0, inf, true, true};
      if (o.has("vtk_interval")) st.vtk_interval = o.real("vtk_interval", 0.0, non_negative, "s");
      if (o.has("series_interval"))
        st.series_interval = o.real("series_interval", 0.0, non_negative, "s");
      if (o.has("checkpoint_interval"))
        st.checkpoint_interval = o.real("checkpoint_interval", 0.0, non_negative, "s");
      if (o.has("thermo_interval"))
        st.thermo_interval = o.real("thermo_interval", 0.0, non_negative, "s");
      o.finish();
    }
    r.finish();
    st.walls = walls;
    st.effective_gravity = gravity;
    st.effective_models = selection;
    s.stages.push_back(std::move(st));
  }
  s.steps = first;
}

}  // namespace pendular
