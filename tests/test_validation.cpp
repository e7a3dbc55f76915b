// Validation pieces: the measured-data format, the Holoborodko differentiator, the
// tracking chain on synthetic tracks from the reference solver, and the parameter fit.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

#include <gtest/gtest.h>

#include "reference/reference_solver.hpp"
#include "pendular/errors.hpp"
#include "src/presets.hpp"
#include "validation/fitting.hpp"
#include "validation/measured_data.hpp"
#include "validation/tracking.hpp"

using namespace pendular;
using namespace pendular::validation;

namespace {
std::string write_temp(const std::string& name, const std::string& text) {
  const auto p = std::filesystem::temp_directory_path() / name;
  std::ofstream(p) << text;
  return p.string();
}
/// The header line followed by one data row (built with append: GCC 12 warns falsely on +).
std::string with_header(const char* row) {
  std::string text =
      "series,radius,density,youngs_modulus,poisson_ratio,restitution_dry,viscosity,film_thickness,"
      "roughness,v0,v0_sigma,e,e_sigma\n";
  text.append(row);
  return text;
}
}  // namespace

TEST(MeasuredData, ShippedSeedDataReads) {
  const auto rows = read_measurements(std::string(PENDULAR_SOURCE_DIR) + "/validation/data/seed_measurements.csv");
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].series, "smooth-stainless-steel");
  EXPECT_EQ(rows[0].v0, 0.205);
  EXPECT_EQ(rows[0].e, 0.41);
  EXPECT_TRUE(std::isnan(rows[0].e_sigma));  // not stated by the seed
  EXPECT_EQ(rows[1].collision.restitution_dry, 0.66);
  EXPECT_EQ(rows[1].collision.liquid.film_thickness, 220e-6);
}

TEST(MeasuredData, BadFilesNameTheProblem) {
  auto message = [](const std::string& text) {
    try {
      read_measurements(write_temp("pendular_bad_data.csv", text));
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message("series,radius\nx,1\n").find("column 'density' is missing"), std::string::npos);
  const std::string negative = with_header("s,0.0127,7960,2e11,0.265,0.9,-3,168e-6,1e-6,0.2,,0.4,\n");
  EXPECT_NE(message(negative).find("liquid.viscosity = -3"), std::string::npos) << message(negative);
  const std::string bad_e = with_header("s,0.0127,7960,2e11,0.265,0.9,3,168e-6,1e-6,0.2,,1.6,\n");
  EXPECT_NE(message(bad_e).find("e = 1.6 is out of range; allowed: -0.5 <= e <= 1.5"), std::string::npos)
      << message(bad_e);
  EXPECT_NE(message(with_header("")).find("no data rows"), std::string::npos);
  // the same name on two pairs of spheres would be fitted as one series
  const std::string twins = with_header(
      "s,0.0127,7960,2e11,0.265,0.9,3,168e-6,1e-6,0.2,,0.4,\n"
      "s,0.0127,7960,2e11,0.265,0.9,3,220e-6,1e-6,0.3,,0.5,\n");
  EXPECT_NE(message(twins).find("series 's' describes two different pairs: film_thickness = 0.000168 on line 2 but "
                                "0.00022 on line 3"),
            std::string::npos)
      << message(twins);
  const std::string latin1 = with_header("M\xFCller,0.0127,7960,2e11,0.265,0.9,3,168e-6,1e-6,0.2,,0.4,\n");
  EXPECT_NE(message(latin1).find("line 2: byte 2 (0xFC) is not UTF-8"), std::string::npos) << message(latin1);
  EXPECT_NE(message(std::string(20'000, 'x') + "\n").size(), 0u);
  EXPECT_LT(message(std::string(20'000, 'x') + "\n").size(), 1000u);  // a long cell is not echoed whole
  try {
    read_measurements(std::filesystem::temp_directory_path().string());
    ADD_FAILURE() << "a directory was read as data";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("is a directory"), std::string::npos) << e.what();
  }
}

TEST(MeasuredData, QuotesCrLfAndAByteOrderMarkRead) {
  std::string text =
      "\xEF\xBB\xBF" + with_header("\"a,\"\"b\"\"\",0.0127,7960,2e11,0.265,0.9,3,168e-6,1e-6,0.2,,0.4,\n");
  for (std::size_t at = text.find('\n'); at != std::string::npos; at = text.find('\n', at + 2)) text.insert(at, "\r");
  const auto rows = read_measurements(write_temp("pendular_quoted_data.csv", text));
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].series, "a,\"b\"");
  EXPECT_EQ(rows[0].e, 0.4);
}

TEST(MeasuredData, NoiseAroundAStickAndTheErrorModelRead) {
  // `track` does not clip e at 0: a stick measured at e = -0.02 is data; the e_error column says
  // how e's error relates to v0's (ratio by default)
  const std::string text =
      "series,radius,density,youngs_modulus,poisson_ratio,restitution_dry,viscosity,film_thickness,roughness,v0,"
      "v0_sigma,e,e_sigma,e_error\n"
      "a,0.0127,7960,2e11,0.265,0.9,3,168e-6,1e-6,0.1,0.002,-0.02,0.01,independent\n"
      "a,0.0127,7960,2e11,0.265,0.9,3,168e-6,1e-6,0.3,0.002,0.4,0.01,\n"
      "a,0.0127,7960,2e11,0.265,0.9,3,168e-6,1e-6,0.3,0.002,0.4,0.01,ratio\n";
  const auto rows = read_measurements(write_temp("pendular_error_models.csv", text));
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[0].e, -0.02);
  EXPECT_EQ(rows[0].e_error, ErrorModel::independent);
  EXPECT_EQ(rows[1].e_error, ErrorModel::ratio);
  EXPECT_EQ(rows[2].e_error, ErrorModel::ratio);
  std::string bad = text;
  bad.replace(bad.find("independent"), 11, "correlated");
  try {
    read_measurements(write_temp("pendular_error_models_bad.csv", bad));
    ADD_FAILURE() << "an unknown error model was read";
  } catch (const InputError& e) {
    EXPECT_NE(
        std::string(e.what()).find("line 2: e_error = \"correlated\" is not allowed; allowed: ratio, independent"),
        std::string::npos)
        << e.what();
  }
}

TEST(MeasuredData, OptionalBridgeColumnsReadOrDefault) {
  // the liquid bridge's columns are optional: read where given, the default case's where the
  // column is absent or the cell empty
  const std::string text =
      "series,radius,density,youngs_modulus,poisson_ratio,restitution_dry,viscosity,film_thickness,roughness,v0,"
      "v0_sigma,e,e_sigma,surface_tension,liquid_density,contact_angle,bridge_volume\n"
      "a,0.0127,7960,2e11,0.265,0.9,3,168e-6,1e-6,0.2,,0.4,,0.03,1100,0.2,30\n"
      "b,0.0127,7960,2e11,0.265,0.9,3,168e-6,1e-6,0.2,,0.4,,,,,\n";
  const auto rows = read_measurements(write_temp("pendular_bridge_columns.csv", text));
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].collision.liquid.surface_tension, 0.03);
  EXPECT_EQ(rows[0].collision.liquid.density, 1100.0);
  EXPECT_EQ(rows[0].collision.model.effects.contact_angle, 0.2);
  EXPECT_EQ(rows[0].collision.model.effects.bridge_volume, 30.0);
  const Case& d = default_case();
  EXPECT_EQ(rows[1].collision.liquid.surface_tension, d.liquid.surface_tension);
  EXPECT_EQ(rows[1].collision.model.effects.bridge_volume, d.model.effects.bridge_volume);
  const auto absent = read_measurements(write_temp(
      "pendular_no_bridge_columns.csv", with_header("s,0.0127,7960,2e11,0.265,0.9,3,168e-6,1e-6,0.2,,0.4,\n")));
  EXPECT_EQ(absent[0].collision.model.effects.bridge_volume, d.model.effects.bridge_volume);
  try {
    read_measurements(write_temp("pendular_bad_bridge.csv",
                                 "series,radius,density,youngs_modulus,poisson_ratio,restitution_dry,viscosity,"
                                 "film_thickness,roughness,v0,v0_sigma,e,e_sigma,bridge_volume\n"
                                 "s,0.0127,7960,2e11,0.265,0.9,3,168e-6,1e-6,0.2,,0.4,,500\n"));
    ADD_FAILURE() << "bridge_volume = 500 was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bridge_volume = 500"), std::string::npos) << e.what();
  }
}

TEST(Holoborodko, ExactForQuadratics) {
  std::vector<double> x;
  const double dt = 2e-4;
  for (int i = 0; i < 20; ++i) x.push_back(3.0 + 0.2 * i * dt - 4.0 * (i * dt) * (i * dt));
  const auto v = holoborodko_velocity(x, dt);
  EXPECT_TRUE(std::isnan(v[0]) && std::isnan(v[1]) && std::isnan(v[19]));
  for (int i = 2; i < 18; ++i) EXPECT_NEAR(v[i], 0.2 - 8.0 * i * dt, 1e-10);  // exact up to rounding
}

TEST(Tracking, NoiseFreeTrackGivesTheReferenceOutcome) {
  const Case& c = preset("stainless-steel-smooth");
  const double v0 = 0.3;
  const Outcome ref = solve_reference(c, v0);
  const auto track = synthetic_track(c, v0, 5000, 0.0, 120, 120, 1);
  const auto r = analyze_track(track, c, TrackSettings{});
  EXPECT_NEAR(r.v0, v0, 1e-9);    // uniform motion: Eq. 18 is exact on it
  EXPECT_NEAR(r.e, ref.e, 3e-7);  // the synthetic trajectory is the event-aware DEM at 1e-7 s
  EXPECT_NEAR(r.St, stokes_number(c, v0), 1e-8);
  EXPECT_GE(r.pre_frames, 50);
}

TEST(Tracking, UncertaintyMatchesTheScatterAt5000FpsAnd50Microns) {
  // The recovered e and St fall within their reported uncertainty in the expected
  // fraction of trials, and the uncertainty matches the scatter.
  const Case& c = preset("stainless-steel-smooth");
  const double v0 = 0.3;
  const double e_true = solve_reference(c, v0).e, St_true = stokes_number(c, v0);
  const int trials = 300;
  int e_inside = 0, St_inside = 0;
  double e_sum2 = 0, St_sum2 = 0, e_sigma = 0, St_sigma = 0;
  for (int k = 0; k < trials; ++k) {
    const auto track = synthetic_track(c, v0, 5000, 50e-6, 120, 120, 1000 + k);
    const auto r = analyze_track(track, c, TrackSettings{});
    e_inside += std::abs(r.e - e_true) <= r.e_sigma;
    St_inside += std::abs(r.St - St_true) <= r.St_sigma;
    e_sum2 += (r.e - e_true) * (r.e - e_true);
    St_sum2 += (r.St - St_true) * (r.St - St_true);
    e_sigma += r.e_sigma / trials;
    St_sigma += r.St_sigma / trials;
  }
  // 68.3 % expected; 300 trials give a binomial spread of 2.7 %, so +-8 % is three sigma
  EXPECT_NEAR(e_inside / double(trials), 0.683, 0.08);
  EXPECT_NEAR(St_inside / double(trials), 0.683, 0.08);
  // the RMS scatter over the mean reported sigma: 1 expected; +-15 % is about three sigma of
  // the RMS estimate from 300 trials
  EXPECT_NEAR(std::sqrt(e_sum2 / trials) / e_sigma, 1.0, 0.15);
  EXPECT_NEAR(std::sqrt(St_sum2 / trials) / St_sigma, 1.0, 0.15);
  // the reported uncertainty is the closed form sigma_x sqrt(80) / (8 dt N v0), N = 50 frames
  EXPECT_NEAR(St_sigma / St_true, 50e-6 * std::sqrt(80.0) / (8.0 / 5000 * 50 * v0), 0.01 * St_sigma / St_true);
}

TEST(Tracking, NearTheCriticalStokesNumber) {
  // e ~ 0.04-0.09 at 1.02-1.05 St_c: the film exit is slow; 40 noisy tracks each, the mean
  // recovered e must agree with the reference within three standard errors of the mean
  const Case& c = preset("stainless-steel-smooth");
  for (double factor : {1.02, 1.05}) {
    const double v0 = factor * 0.1522837888;  // St_c = 2.2807 for this preset
    const double e_true = solve_reference(c, v0).e;
    double sum = 0.0, sigma = 0.0;
    const int trials = 40;
    for (int k = 0; k < trials; ++k) {
      const auto r = analyze_track(synthetic_track(c, v0, 5000, 50e-6, 120, 120, 77 + k), c, TrackSettings{});
      sum += r.e;
      sigma += r.e_sigma;
    }
    EXPECT_NEAR(sum / trials, e_true, 3.0 * (sigma / trials) / std::sqrt(double(trials))) << factor;
  }
}

TEST(Tracking, TooFewFramesBeforeTheCollisionIsBadInput) {
  const Case& c = preset("stainless-steel-smooth");
  const auto track = synthetic_track(c, 0.3, 5000, 50e-6, 40, 120, 7);
  EXPECT_THROW(analyze_track(track, c, TrackSettings{}), InputError);
}

TEST(Fitting, RecoversAKnownGlassTransitionPressure) {
  // truth: the CVODE reference at P_gt = 20 MPa with noise; the fit uses the closed form
  const Case base = preset("stainless-steel-smooth");
  std::vector<Measurement> points;
  std::mt19937_64 rng(42);
  std::normal_distribution<double> noise(0.0, 0.01);
  for (int i = 0; i < 12; ++i) {
    Measurement m;
    m.series = std::string(1, i < 6 ? 'a' : 'b');
    m.collision = base;
    m.collision.model.glass_transition_pressure = 20e6;
    m.v0 = impact_speed(base, 3.0 + 1.5 * i);
    m.e = solve_reference(m.collision, m.v0).e + noise(rng);
    m.e_sigma = 0.01;
    m.v0_sigma = std::nan("");
    points.push_back(m);
  }
  const FitResult f = fit_parameter(points, FitParameter::glass_transition_pressure);
  EXPECT_NEAR(f.value, 20e6, 3 * f.stderr_value);  // within three standard errors
  EXPECT_LT(f.stderr_value, 0.3 * f.value);
  EXPECT_GT(f.chi2_dof, 0.2);  // 11 dof: chi2/dof is 1 +- 0.43; these bounds are +-2 sigma
  EXPECT_LT(f.chi2_dof, 1.9);
  EXPECT_EQ(f.dof, 11);
  EXPECT_TRUE(f.weighted);
}

TEST(Fitting, RecoversAConstantMinimumSeparation) {
  Case base = preset("stainless-steel-32.5um");
  base.model.min_separation = MinSeparation::constant;
  base.model.roughness = 25e-6;
  std::vector<Measurement> points;
  for (int i = 0; i < 8; ++i) {
    Measurement m;
    m.series = "rough";
    m.collision = base;
    m.v0 = impact_speed(base, 4.0 + 2.0 * i);
    m.e = solve_reference(base, m.v0).e;  // noise-free
    m.e_sigma = 0.01;
    m.v0_sigma = 0.04 * m.v0;
    points.push_back(m);
  }
  const FitResult f = fit_parameter(points, FitParameter::roughness);
  EXPECT_NEAR(f.value, 25e-6, 1e-10);  // exact data: only the reference's 1e-9 in e remains
  EXPECT_LT(f.chi2, 1e-6);
}

TEST(Fitting, NoInformationIsBadInput) {
  Measurement m;
  m.series = "stuck";
  m.collision = preset("stainless-steel-smooth");
  m.v0 = 0.05;
  m.e = 0.0;
  m.e_sigma = 0.01;
  m.v0_sigma = std::nan("");
  EXPECT_THROW(fit_parameter({m}, FitParameter::glass_transition_pressure), InputError);
}
