// The descriptor rows of the switches and effects, and the one capability predicate: every value
// has exactly one row, names parse back to their value, both spellings of an effect key read the
// same case, ranges are the rows' own, and each solver's refusals come from unsupported().
#include <set>
#include <string>

#include <gtest/gtest.h>

#include "src/capabilities.hpp"
#include "src/case_io.hpp"
#include "src/effects.hpp"
#include "pendular/errors.hpp"
#include "src/switches.hpp"

using namespace pendular;

namespace {

/// Every enumerator 0..count-1 has one row, names are unique, and each name parses to its value.
template <class Enum, class Traits, std::size_t N>
void expect_complete(const ChoiceTable<Enum, Traits, N>& table, int count) {
  ASSERT_EQ(static_cast<int>(N), count) << table.what;
  std::set<std::string_view> names;
  for (int i = 0; i < count; ++i) {
    const auto value = static_cast<Enum>(i);
    EXPECT_EQ(table.row(value).value, value) << table.what << " value " << i << " has no row";
    EXPECT_TRUE(names.insert(table.name(value)).second) << table.what << ": " << table.name(value) << " twice";
    EXPECT_EQ(parse_choice(table, "field", table.name(value)), value);
  }
}

}  // namespace

TEST(Descriptors, EverySwitchValueHasOneRowAndParsesBack) {
  expect_complete(contact_laws, 3);
  expect_complete(damping_modes, 2);
  expect_complete(lubrication_laws, 5);
  expect_complete(min_separation_criteria, 3);
  expect_complete(capillary_forms, 2);
  expect_complete(dem_schemes, 2);
  expect_complete(dem_readouts, 2);
  expect_complete(solver_kinds, 3);
}

TEST(Descriptors, AnUnknownNameIsRefusedWithTheAllowedList) {
  try {
    parse_choice(lubrication_laws, "model.lubrication", "stokes");
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "model.lubrication = \"stokes\" is not allowed; allowed: davis, reynolds, washino, truncated, none");
  }
}

TEST(Descriptors, EffectKeysAreUniqueSnakeCaseAndTheirAliasesReadTheSameCase) {
  std::set<std::string_view> keys;
  for (const EffectSpec& s : effect_specs) {
    EXPECT_TRUE(keys.insert(s.key).second) << s.key;
    EXPECT_EQ(std::string(s.key).find('-'), std::string::npos) << s.key << " is not snake_case";
    EXPECT_EQ(find_effect_key(s.key), &s);
    if (!s.alias.empty()) {
      EXPECT_EQ(find_effect_key(s.alias), &s);
    }
  }
  const Case snake = load_case({std::nullopt,
                                std::nullopt,
                                {"model.effects.bridge_stretch=0.5", "model.effects.contact_angle=0.2",
                                 "model.effects.capillary_form=\"rabinovich\""}});
  const Case kebab = load_case({std::nullopt,
                                std::nullopt,
                                {"model.effects.bridge-stretch=0.5", "model.effects.contact-angle=0.2",
                                 "model.effects.capillary-form=\"rabinovich\""}});
  EXPECT_EQ(to_json(snake), to_json(kebab));
  EXPECT_EQ(to_json(snake)["model"]["effects"]["bridge_stretch"].get<double>(), 0.5);
}

TEST(Descriptors, EffectRangesComeFromTheRows) {
  const EffectSpec& barus = *find_effect_key("barus");
  EXPECT_TRUE(in_range(barus, 0.0, 1e-4));
  EXPECT_TRUE(in_range(barus, 1e-5, 1e-4));
  EXPECT_FALSE(in_range(barus, 1.1e-5, 1e-4));
  EXPECT_FALSE(in_range(barus, -1e-9, 1e-4));
  const EffectSpec& angle = *find_effect_key("contact_angle");
  EXPECT_FALSE(in_range(angle, 1.5, 1e-4));  // open upper bound
  EXPECT_EQ(range_text(angle, "contact-angle", 1e-4), "0 <= contact-angle < 1.5 rad");
  const EffectSpec& roughness = *find_effect_key("roughness");
  EXPECT_TRUE(in_range(roughness, 1e-4, 1e-4));  // up to the case's own film thickness
  EXPECT_FALSE(in_range(roughness, 2e-4, 1e-4));
  // the film effects (and only they) need a film law
  for (const EffectSpec& s : effect_specs) EXPECT_EQ(s.needs_film_law(), s.kind == EffectKind::film) << s.key;
}

TEST(Descriptors, OneCapabilityPredicateSaysWhichSolverRunsACase) {
  const Case base = load_case({std::nullopt, std::nullopt, {}});
  for (SolverKind s : {SolverKind::reference, SolverKind::closed_form, SolverKind::dem}) {
    EXPECT_FALSE(unsupported(base, s)) << to_string(s);
  }
  Case washino = base;
  washino.model.lubrication = Lubrication::washino;
  EXPECT_NE(unsupported(washino, SolverKind::closed_form).value_or("").find("model.lubrication = \"washino\""),
            std::string::npos);
  EXPECT_FALSE(unsupported(washino, SolverKind::dem));
  Case effects = base;
  effects.model.effects.capillary = 1.0;
  EXPECT_FALSE(unsupported(effects, SolverKind::reference));
  EXPECT_TRUE(unsupported(effects, SolverKind::closed_form));
  EXPECT_NE(unsupported(effects, SolverKind::dem).value_or("").find("[model.effects]"), std::string::npos);
  Case timed = base;
  timed.model.time_limit = 0.2;
  EXPECT_NE(unsupported(timed, SolverKind::closed_form).value_or("").find("model.time_limit"), std::string::npos);
  EXPECT_THROW(require_supported(timed, SolverKind::closed_form), InputError);
}
