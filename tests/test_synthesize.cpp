// Synthetic measured data: reproducible from its seed, noise as the tracking error model
// says, the truth model's effects in the data, the file readable as measured data, bad designs
// refused by name.
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "reference/reference_solver.hpp"
#include "pendular/errors.hpp"
#include "src/presets.hpp"
#include "validation/synthesize.hpp"

using namespace pendular;
using namespace pendular::validation;

namespace {

std::string write_design(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / name;
  std::ofstream(path) << text;
  return path.string();
}

const char* one_speed = R"(seed = 3
[noise]
fps = 5000
sigma_x = 50e-6
window = 50
[[series]]
name = "smooth"
preset = "stainless-steel-smooth"
v0 = [0.3, 0.3]
points = 400
)";

}  // namespace

TEST(Synthesize, SameSeedSameDataOtherSeedOtherData) {
  Design d = read_design(write_design("pendular_syn_seed.toml", one_speed));
  d.series[0].points = 20;
  const auto a = synthesize(d), b = synthesize(d);
  d.seed = 4;
  const auto c = synthesize(d);
  ASSERT_EQ(a.size(), 20u);
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].e, b[i].e);
    EXPECT_EQ(a[i].v0, b[i].v0);
  }
  EXPECT_NE(a[0].e, c[0].e);
}

TEST(Synthesize, NoiseIsTheTrackingErrorModel) {
  const Design d = read_design(write_design("pendular_syn_noise.toml", one_speed));
  const auto rows = synthesize(d);
  Case truth = preset("stainless-steel-smooth");
  const double e_true = solve_reference(truth, 0.3).e;
  const double sigma = speed_sigma(d.noise);
  EXPECT_NEAR(sigma, std::sqrt(2.0) * 50e-6 * std::sqrt(40.0) / (8.0 * 2e-4 * 50.0), 1e-15);
  double mean = 0.0, pulls = 0.0, v0_pulls = 0.0;
  for (const Measurement& m : rows) {
    mean += (m.e - e_true) / rows.size();
    pulls += std::pow((m.e - e_true) / m.e_sigma, 2) / rows.size();
    v0_pulls += std::pow((m.v0 - 0.3) / m.v0_sigma, 2) / rows.size();
  }
  const double se = std::sqrt(1.0 + e_true * e_true) * sigma / 0.3 / std::sqrt(400.0);
  EXPECT_LT(std::abs(mean), 3.0 * se);      // unbiased to 3 standard errors
  EXPECT_NEAR(std::sqrt(pulls), 1.0, 0.1);  // e_sigma is the scatter (400 draws: 3.5 % sd)
  EXPECT_NEAR(std::sqrt(v0_pulls), 1.0, 0.1);
}

TEST(Synthesize, IndependentErrorsAreDrawnApartFromV0) {
  // e measured apart from v0 (noise.e_error = "independent"): e_true + N(0, e_sigma), its error
  // uncorrelated with v0's (a tracked ratio's correlates, -e / sqrt(1 + e^2) ~ -0.5 here), a
  // stuck pair read as 0, and the model named in the file's e_error column
  const std::string noise = "seed = 3\n[noise]\ne_error = \"independent\"\ne_sigma = 0.02\n";
  const std::string series = "[[series]]\nname = \"smooth\"\npreset = \"stainless-steel-smooth\"\n";
  const Design d =
      read_design(write_design("pendular_syn_independent.toml", noise + series + "v0 = [0.3, 0.3]\npoints = 400\n"));
  const Design ratio = read_design(write_design("pendular_syn_ratio.toml", one_speed));
  const double e_true = solve_reference(preset("stainless-steel-smooth"), 0.3).e;
  auto moments = [&](const std::vector<Measurement>& rows) {
    double mean = 0.0, pulls = 0.0, cov = 0.0, var_e = 0.0, var_v = 0.0;
    for (const Measurement& m : rows) {
      const double de = m.e - e_true, dv = m.v0 - 0.3;
      mean += de / rows.size();
      pulls += std::pow(de / m.e_sigma, 2) / rows.size();
      cov += de * dv;
      var_e += de * de;
      var_v += dv * dv;
    }
    return std::array<double, 3>{mean, std::sqrt(pulls), cov / std::sqrt(var_e * var_v)};
  };
  const auto rows = synthesize(d);
  const auto [mean, pull_spread, correlation] = moments(rows);
  for (const Measurement& m : rows) {
    EXPECT_EQ(m.e_error, ErrorModel::independent);
    EXPECT_EQ(m.e_sigma, 0.02);
  }
  EXPECT_LT(std::abs(mean), 3.0 * 0.02 / std::sqrt(400.0));  // unbiased to 3 standard errors
  EXPECT_NEAR(pull_spread, 1.0, 0.1);                        // 400 draws: 3.5 % sd
  EXPECT_LT(std::abs(correlation), 0.15);                    // 3 / sqrt(400)
  EXPECT_LT(moments(synthesize(ratio))[2], -0.3);            // the tracked ratio's does correlate
  // well below St_c (0.05 m/s; 0.15 m/s at the preset's 9 MPa): no rebound seen, e = 0
  const Design stick =
      read_design(write_design("pendular_syn_stick.toml", noise + series + "v0 = [0.05, 0.05]\npoints = 5\n"));
  for (const Measurement& m : synthesize(stick)) EXPECT_EQ(m.e, 0.0);
  const std::string path = (std::filesystem::temp_directory_path() / "pendular_syn_independent.csv").string();
  write_measurements(path, synthesize(stick), stick);
  for (const Measurement& m : read_measurements(path)) EXPECT_EQ(m.e_error, ErrorModel::independent);
}

TEST(Synthesize, TheTruthModelsEffectsAndOffsetsAreInTheData) {
  // h_min = 80 um, twice the glass-transition gap at these speeds
  const std::string text = std::string(one_speed) + "[truth.effects]\nroughness = 80e-6\n";
  Design d = read_design(write_design("pendular_syn_truth.toml", text));
  d.series[0].points = 100;
  const auto rows = synthesize(d);
  const double e_baseline = solve_reference(preset("stainless-steel-smooth"), 0.3).e;
  double mean = 0.0;
  for (const Measurement& m : rows) mean += m.e / rows.size();
  const double standard_error = speed_sigma(d.noise) * std::sqrt(1.0 + mean * mean) / 0.3 / std::sqrt(100.0);
  EXPECT_GT(mean - e_baseline, 10.0 * standard_error);        // the earlier lock-up, far above the noise
  EXPECT_DOUBLE_EQ(rows[0].collision.liquid.viscosity, 3.0);  // the file keeps the nominal values
  EXPECT_FALSE(rows[0].collision.model.effects.any());        // and says nothing of the truth
  // a per-series viscosity offset moves a series' points together
  Design offset = read_design(
      write_design("pendular_syn_offset.toml", std::string(one_speed) + "[[series]]\nname = \"twin\"\npreset = "
                                                                        "\"stainless-steel-smooth\"\nv0 = [0.3, 0.3]\n"
                                                                        "points = 400\n"));
  offset.noise.viscosity_offset = 0.2;
  offset.noise.sigma_x = 0.0;
  const auto twin = synthesize(offset);
  EXPECT_NE(twin.front().e, twin.back().e);     // two series, two hidden viscosities
  EXPECT_DOUBLE_EQ(twin.front().e, twin[1].e);  // noise-free: one value per series
}

TEST(Synthesize, WrittenFileReadsBackAsMeasuredData) {
  Design d = read_design(write_design("pendular_syn_file.toml", one_speed));
  d.series[0].points = 12;
  const auto rows = synthesize(d);
  const std::string path = (std::filesystem::temp_directory_path() / "pendular_syn.csv").string();
  write_measurements(path, rows, d);
  const auto back = read_measurements(path);
  ASSERT_EQ(back.size(), rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    EXPECT_EQ(back[i].e, rows[i].e);  // 17 digits round-trip exactly
    EXPECT_EQ(back[i].v0, rows[i].v0);
    EXPECT_EQ(back[i].series, "smooth");
  }
}

TEST(Synthesize, HostileSeriesNamesReadBack) {
  Design d = read_design(write_design("pendular_syn_hostile.toml", one_speed));
  d.series[0].points = 3;
  for (const std::string name : {"a,b", "say \"hi\"", "two\nlines", " padded ", "#hash", "µm ∅"}) {
    d.series[0].name = name;
    const auto rows = synthesize(d);
    const std::string path = (std::filesystem::temp_directory_path() / "pendular_syn_hostile.csv").string();
    write_measurements(path, rows, d);
    const auto back = read_measurements(path);
    ASSERT_EQ(back.size(), rows.size()) << name;
    for (const Measurement& m : back) EXPECT_EQ(m.series, name);
  }
}

TEST(Synthesize, BadDesignsAreRefusedByName) {
  auto error_of = [](const std::string& text) {
    try {
      read_design(write_design("pendular_syn_bad.toml", text));
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error_of("seed = 1\n").find("no [[series]]"), std::string::npos);
  EXPECT_NE(error_of("colour = 1\n").find("colour"), std::string::npos);
  EXPECT_NE(error_of(std::string(one_speed) + "[noise2]\n").find("noise2"), std::string::npos);
  EXPECT_NE(error_of("[[series]]\nname = \"a\"\nv0 = [0.5, 0.1]\n").find("v0"), std::string::npos);
  EXPECT_NE(error_of("[[series]]\nname = \"a\"\nv0 = [0.1, 0.5]\npoints = 0\n").find("points"), std::string::npos);
  EXPECT_NE(error_of(std::string(one_speed) + "[truth.effects]\nmagic = 1\n").find("model.effects.magic"),
            std::string::npos);
  EXPECT_NE(error_of("[noise]\ne_error = \"both\"\n[[series]]\nname = \"a\"\nv0 = [0.1, 0.5]\n").find("noise.e_error"),
            std::string::npos);
  EXPECT_NE(error_of("[noise]\ne_sigma = 0\n[[series]]\nname = \"a\"\nv0 = [0.1, 0.5]\n").find("noise.e_sigma"),
            std::string::npos);
}
