// Configuration: every kind of bad input gives an InputError naming file:line:col and the key.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "pendular/core/error.hpp"
#include "pendular/io/config.hpp"
#include "pendular/setup/collision_spec.hpp"
#include "test_support.hpp"

namespace pendular {
namespace {

using testing::TempFile;

std::string load_error(const std::string& toml) {
  TempFile f("case.toml", toml);
  try {
    Config::load(f.path());
  } catch (const InputError& e) {
    std::string msg = e.what();
    // Make the message independent of the temporary directory.
    const std::string dir = f.dir().string() + "/";
    for (auto pos = msg.find(dir); pos != std::string::npos; pos = msg.find(dir))
      msg.erase(pos, dir.size());
    return msg;
  }
  ADD_FAILURE() << "no error for:\n" << toml;
  return {};
}

TEST(Config, DefaultsAreThePapersStainlessSteelCase) {
  const Config c = Config::defaults();
  EXPECT_DOUBLE_EQ(c.real("sphere1.radius"), 0.0127);
  EXPECT_DOUBLE_EQ(c.real("sphere1.density"), 7960);
  EXPECT_DOUBLE_EQ(c.real("sphere1.speed"), 0.18);
  EXPECT_DOUBLE_EQ(c.real("contact.restitution"), 0.9);
  EXPECT_DOUBLE_EQ(c.real("run.time_step"), 1e-7);
  EXPECT_EQ(c.text("contact.model"), "hertz");
}

TEST(Config, ReadsValuesAndRecordsTheirOrigin) {
  TempFile f("case.toml", "[sphere1]\nradius = 0.01\nspeed = 1\n[contact]\nmodel = \"hooke\"\n");
  const Config c = Config::load(f.path());
  EXPECT_DOUBLE_EQ(c.real("sphere1.radius"), 0.01);
  EXPECT_DOUBLE_EQ(c.real("sphere1.speed"), 1.0);  // integers are accepted for reals
  EXPECT_EQ(c.text("contact.model"), "hooke");
  EXPECT_EQ(c.origin("sphere1.radius").line, 2U);
  EXPECT_TRUE(c.is_explicit("sphere1.radius"));
  EXPECT_FALSE(c.is_explicit("sphere2.radius"));
  EXPECT_EQ(c.case_name(), "case");
}

TEST(Config, MissingFile) {
  try {
    Config::load("/nonexistent/case.toml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string{e.what()}.find("/nonexistent/case.toml: error: cannot read"),
              std::string::npos);
  }
}

TEST(Config, BadTomlNamesLineAndColumn) {
  const std::string m = load_error("[sphere1]\nradius = = 3\n");
  EXPECT_NE(m.find("case.toml:2:"), std::string::npos) << m;
  EXPECT_NE(m.find("invalid TOML"), std::string::npos) << m;
}

TEST(Config, UnknownKeyWithSuggestion) {
  const std::string m = load_error("[sphere1]\nradus = 0.01\n");
  EXPECT_NE(m.find("case.toml:2:9: error: key 'sphere1.radus': unknown key"), std::string::npos)
      << m;
  EXPECT_NE(m.find("did you mean 'sphere1.radius'"), std::string::npos) << m;
}

TEST(Config, UnknownTable) {
  const std::string m = load_error("[sphere3]\nradius = 0.01\n");
  EXPECT_NE(m.find("key 'sphere3'"), std::string::npos) << m;
}

TEST(Config, WrongType) {
  const std::string m = load_error("[sphere1]\nradius = \"big\"\n");
  EXPECT_NE(m.find("case.toml:2:10: error: key 'sphere1.radius': expected real but got a string"),
            std::string::npos)
      << m;
  EXPECT_NE(m.find("valid: (0, 1] m"), std::string::npos) << m;
}

TEST(Config, NegativeValueNamesRange) {
  const std::string m = load_error("[sphere1]\ndensity = -7960\n");
  EXPECT_NE(m.find("case.toml:2:11: error: key 'sphere1.density': -7960 is out of range"),
            std::string::npos)
      << m;
  EXPECT_NE(m.find("valid: (0, 100000] kg/m^3"), std::string::npos) << m;
}

TEST(Config, NanIsRejected) {
  const std::string m = load_error("[contact]\nrestitution = nan\n");
  EXPECT_NE(m.find("case.toml:2:15: error: key 'contact.restitution': nan is not a finite number"),
            std::string::npos)
      << m;
}

TEST(Config, OutOfRange) {
  const std::string m = load_error("[contact]\nrestitution = 1.5\n");
  EXPECT_NE(m.find("key 'contact.restitution': 1.5 is out of range; valid: (0, 1]"),
            std::string::npos)
      << m;
}

TEST(Config, UnknownChoiceListsValidOnes) {
  const std::string m = load_error("[contact]\nmodel = \"hertzian\"\n");
  EXPECT_NE(m.find("unknown value \"hertzian\"; valid: one of hertz, hooke"), std::string::npos)
      << m;
}

TEST(Config, FilmThickerThanParticle) {
  const std::string m = load_error("[sphere2]\nradius = 0.001\nfilm_thickness = 0.002\n");
  EXPECT_NE(m.find("case.toml:3:18: error: key 'sphere2.film_thickness'"), std::string::npos) << m;
  EXPECT_NE(m.find("not thinner than the particle radius"), std::string::npos) << m;
}

TEST(Config, FilmAndLiquidContentAreExclusive) {
  const std::string m = load_error("[sphere2]\nfilm_thickness = 1e-4\nliquid_content = 0.01\n");
  EXPECT_NE(m.find("case.toml:3:18: error: key 'sphere2.liquid_content': give either"),
            std::string::npos)
      << m;
}

TEST(Config, WetModelKeysAreRangeChecked) {
  EXPECT_NE(load_error("[liquid]\nviscosity = -3\n")
                .find("case.toml:2:13: error: key 'liquid.viscosity': -3 is out of range; valid: "
                      "(0, 1000000] Pa s"),
            std::string::npos);
  EXPECT_NE(load_error("[model]\nglass_transition_pressure = 0\n")
                .find("key 'model.glass_transition_pressure': 0 is out of range"),
            std::string::npos);
  EXPECT_NE(load_error("[model]\nmin_gap_ratio = 1.0\n")
                .find("key 'model.min_gap_ratio': 1 is out of range; valid: (0, 1)"),
            std::string::npos);
  const std::string m = load_error("[model]\nname = \"nase\"\n");
  EXPECT_NE(m.find("unknown value \"nase\"; valid: one of dry, easo, washino, davis-og, davis-pgt"),
            std::string::npos)
      << m;
}

TEST(Config, DavisWithoutFilmAndMinGapBeyondFilmAreRefused) {
  TempFile dry("dry.toml", "[model]\nname = \"davis-og\"\n");
  const Config c = Config::load(dry.path());
  try {
    collision_spec_from(c);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string{e.what()}.find("dry.toml:2:8: error: key 'model.name': model davis-og "
                                         "acts only through the liquid films"),
              std::string::npos)
        << e.what();
  }
  TempFile gap("gap.toml",
               "[sphere2]\nfilm_thickness = 1e-4\n[model]\nname = \"davis-og\"\nmin_gap = 2e-4\n");
  try {
    collision_spec_from(Config::load(gap.path()));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string{e.what()}.find("gap.toml:5:11: error: key 'model.min_gap'"),
              std::string::npos)
        << e.what();
  }
}

TEST(Config, OverridesUseDottedKeysAndTomlValues) {
  Config c = Config::defaults();
  c.apply_override("sphere1.speed=0.5");
  c.apply_override("contact.model=hooke");
  c.apply_override("contact.model=\"hertz\"");
  EXPECT_DOUBLE_EQ(c.real("sphere1.speed"), 0.5);
  EXPECT_EQ(c.text("contact.model"), "hertz");
  EXPECT_EQ(c.origin("sphere1.speed").describe(), "--set sphere1.speed=0.5");
}

TEST(Config, BadOverridesAreInputErrors) {
  Config c = Config::defaults();
  EXPECT_THROW(c.apply_override("sphere1.speed"), InputError);
  EXPECT_THROW(c.apply_override("sphere1.sped=1"), InputError);
  EXPECT_THROW(c.apply_override("sphere1.speed=fast"), InputError);
  EXPECT_THROW(c.apply_override("sphere1.speed=-1"), InputError);
  try {
    c.apply_override("run.time_step=0");
  } catch (const InputError& e) {
    EXPECT_NE(std::string{e.what()}.find("--set run.time_step=0: error: key 'run.time_step'"),
              std::string::npos)
        << e.what();
  }
}

TEST(Config, EffectiveConfigRoundTripsThroughToml) {
  Config c = Config::defaults();
  c.apply_override("sphere2.radius=0.004");
  c.apply_override("run.initial_gap=1e-5");
  TempFile f("effective.toml", c.to_toml());
  const Config back = Config::load(f.path());
  EXPECT_EQ(back.to_json(), c.to_json());
}

}  // namespace
}  // namespace pendular
