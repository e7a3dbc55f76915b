// The command-line contract (docs/commands.md), run against the built `pendular`:
// JSON keys, exit status 0/2, messages that name the field, and no output file on bad input.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iterator>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace {

struct Result {
  int status;
  std::string out;  ///< stdout and stderr together
};

Result run(const std::string& args, bool merge_stderr = true) {
  const std::string command = std::string(PENDULAR_BIN) + " " + args + (merge_stderr ? " 2>&1" : " 2>/dev/null");
  FILE* pipe = popen(command.c_str(), "r");
  std::string out;
  std::array<char, 4096> buffer{};
  while (std::size_t n = fread(buffer.data(), 1, buffer.size(), pipe)) out.append(buffer.data(), n);
  const int status = pclose(pipe);
  return {WEXITSTATUS(status), out};
}

nlohmann::json json_of(const std::string& args) {
  const Result r = run(args + " --json", false);
  EXPECT_EQ(r.status, 0) << args;
  return nlohmann::json::parse(r.out);
}

std::string temp_path(const std::string& name) {
  const auto p = std::filesystem::temp_directory_path() / name;
  std::filesystem::remove(p);
  return p.string();
}

/// A command line that must be refused as bad input, and a text its message must contain.
struct Refusal {
  std::string args, needle;
};

/// Runs it and checks exit status 2 and the text; returns the run for further checks.
Result expect_refused(const Refusal& b) {
  const Result r = run(b.args);
  EXPECT_EQ(r.status, 2) << b.args << "\n" << r.out;
  EXPECT_NE(r.out.find(b.needle), std::string::npos) << b.args << "\n" << r.out;
  return r;
}

/// The clean synthetic design's data (seed 5) as a measured-data file in the temporary folder.
std::string clean_data(const std::string& name) {
  const std::string path = temp_path(name);
  EXPECT_EQ(run(std::string("synthesize --design ") + PENDULAR_SOURCE_DIR +
                "/validation/designs/clean.toml --seed 5 --out " + path)
                .status,
            0);
  return path;
}

}  // namespace

TEST(Cli, CollideJsonHasTheContractKeys) {
  const auto j = json_of("collide --preset stainless-steel-smooth --v0 0.205");
  for (const char* key : {"St", "v0", "e", "outcome", "events", "stats"}) EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["outcome"], "rebound");
  EXPECT_NEAR(j["e"].get<double>(), 0.392, 0.001);
  EXPECT_EQ(j["events"].back()["name"], "separation");
  EXPECT_GT(j["stats"]["steps"].get<long>(), 0);
  const auto closed = json_of("collide --v0 0.205 --solver closed-form");
  EXPECT_NEAR(closed["e"].get<double>(), j["e"].get<double>(), 1e-9);  // the reference's claimed accuracy
}

TEST(Cli, CollideByStokesNumber) {
  const auto j = json_of("collide --preset alumina-smooth --St 7.5 --set model.lubrication=reynolds");
  EXPECT_NEAR(j["St"].get<double>(), 7.5, 1e-12);
  EXPECT_EQ(j["case"]["model"]["lubrication"], "reynolds");
}

TEST(Cli, DemJsonHasTheReferenceKeysAndSteps) {
  const auto j = json_of("collide --St 5 --solver dem --readout film-exit --scheme event-aware");
  for (const char* key : {"St", "v0", "e", "outcome", "events", "stats"}) EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_GT(j["dem"]["steps"].get<long>(), 1000);
  EXPECT_EQ(j["dem"]["readout"], "film-exit");
  const auto ref = json_of("collide --St 5");
  EXPECT_NEAR(j["e"].get<double>(), ref["e"].get<double>(), 1e-7);  // second order at dt = 1e-8 s
}

TEST(Cli, TrackAndFit) {
  const std::string tracks = temp_path("pendular_cli_tracks.csv");
  ASSERT_EQ(run("synthesize-track --preset stainless-steel-smooth --v0 0.25 --seed 3 --out " + tracks).status, 0);
  EXPECT_EQ(run("track " + tracks).status, 2);  // St needs the case
  const auto t = json_of("track " + tracks + " --preset stainless-steel-smooth");
  for (const char* key : {"v0", "v0_sigma", "St", "e", "e_sigma"}) EXPECT_TRUE(t.contains(key)) << key;
  EXPECT_NEAR(t["v0"].get<double>(), 0.25, 5 * t["v0_sigma"].get<double>());
  const auto f = json_of(std::string("fit --data ") + PENDULAR_SOURCE_DIR +
                         "/validation/data/seed_measurements.csv --param glass_transition_pressure");
  for (const char* key : {"param", "value", "stderr", "chi2_dof"}) EXPECT_TRUE(f.contains(key)) << key;
  EXPECT_GT(f["value"].get<double>(), 1e6);
}

TEST(Cli, FilmJsonAndBadImage) {
  const std::string png = temp_path("pendular_cli_film.pgm");
  {  // a dark disk of radius 100 pixels on a bright background, as a binary PGM
    std::ofstream img(png, std::ios::binary);
    img << "P5\n300 300\n255\n";
    for (int y = 0; y < 300; ++y) {
      for (int x = 0; x < 300; ++x) {
        const double r = std::hypot(x - 150.0, y - 150.0);
        img.put(static_cast<char>(r <= 100.0 ? 30 : 220));
      }
    }
  }
  const auto j = json_of("film " + png + " --pixel-size 1e-5 --radius 0.9e-3");
  ASSERT_EQ(j.size(), 1u);
  EXPECT_NEAR(j[0]["thickness"].get<double>(), 1.005e-3 - 0.9e-3, 1e-5);  // edge at 100.5 px, within a pixel
  EXPECT_TRUE(j[0].contains("thickness_sigma"));
  const std::string text = temp_path("pendular_cli_notimage.png");
  std::ofstream(text) << "hello";
  const Result r = run("film " + text + " --pixel-size 1e-5 --radius 1e-3 --out " + temp_path("pendular_cli_drain"));
  EXPECT_EQ(r.status, 2);
  EXPECT_FALSE(std::filesystem::exists(temp_path("pendular_cli_drain")));
}

TEST(Cli, ValidationBadInput) {
  const std::string bad = temp_path("pendular_cli_bad_data.csv");
  std::ofstream(bad) << "series,radius\nx,1\n";
  const Result r = run("fit --data " + bad + " --param roughness --plot " + temp_path("pendular_cli_fitplot"));
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("column 'density' is missing"), std::string::npos) << r.out;
  EXPECT_FALSE(std::filesystem::exists(temp_path("pendular_cli_fitplot")));
  EXPECT_EQ(
      run(std::string("fit --data ") + PENDULAR_SOURCE_DIR + "/validation/data/seed_measurements.csv --param colour")
          .status,
      2);
  const std::string short_track = temp_path("pendular_cli_short.csv");
  ASSERT_EQ(run("synthesize-track --frames-before 30 --out " + short_track).status, 0);
  const Result s = run("track " + short_track + " --preset stainless-steel-smooth");
  EXPECT_EQ(s.status, 2);
  EXPECT_NE(s.out.find("too few frames before the collision"), std::string::npos) << s.out;
}

TEST(Cli, CriticalJson) {
  const auto j = json_of("critical --preset stainless-steel-smooth");
  EXPECT_NEAR(j["St_c"].get<double>(), 2.2807, 1e-3);
  EXPECT_GT(j["solves"].get<int>(), 3);
}

TEST(Cli, PresetsJsonListsAllTen) {
  const auto j = json_of("presets");
  ASSERT_EQ(j.size(), 10u);
  EXPECT_EQ(j[9]["name"], "alumina-57um");
  EXPECT_EQ(j[9]["model"]["roughness"], 57e-6);
}

TEST(Cli, TableCsvAndHdf5) {
  const std::string csv = temp_path("pendular_cli_table.csv");
  ASSERT_EQ(run("table --St 0.5:20:5 --out " + csv).status, 0);
  std::ifstream in(csv);
  std::string line;
  while (std::getline(in, line) && line.rfind('#', 0) == 0) {
  }
  EXPECT_EQ(line.rfind("St,v0,e,outcome,", 0), 0u) << line;
  const std::string h5 = temp_path("pendular_cli_table.h5");
  ASSERT_EQ(run("table --v0 0.1,0.2,0.3 --log --out " + h5).status, 0);
  EXPECT_TRUE(std::filesystem::exists(h5));
}

TEST(Cli, BadInputExitsTwoNamesTheFieldAndWritesNothing) {
  const std::string out = temp_path("pendular_cli_bad.csv");
  struct Bad {
    std::string args;
    std::string needle;
  };
  const Bad cases[] = {
      {"table --St 0.5:20:5 --set sphere.restitution_dry=1.5", "sphere.restitution_dry = 1.5"},
      {"table --St 0.5:20:5 --set sphere.restitution_dry=0", "sphere.restitution_dry = 0"},
      {"table --St 0.5:20:5 --set liquid.film_thickness=0", "liquid.film_thickness = 0"},
      {"table --St 0.5:20:5 --set liquid.film_thickness=-1e-4", "liquid.film_thickness"},
      {"table --St 0.5:20:5 --set liquid.viscosity=nan", "liquid.viscosity = nan"},
      {"table --St 0.5:20:5 --set model.typo=1", "model.typo"},
      {"table --St 0.5:20:5 --preset unobtainium", "unobtainium"},
      {"table --St 0.5:20", "start:stop:count"},
      {"table --St 0.5:x:5", "\"x\" is not a number"},
      {"table --St 20:0.5:5", "must exceed start"},
      {"table --St 0.5:20:1", "count"},
      {"table --St -1,2", "out of range"},
      {"table --St 0.5:20:5 --solver magic", "--solver"},
  };
  for (const Bad& b : cases) {
    const Result r = run(b.args + " --out " + out);
    EXPECT_EQ(r.status, 2) << b.args << "\n" << r.out;
    EXPECT_NE(r.out.find(b.needle), std::string::npos) << b.args << "\n" << r.out;
    EXPECT_FALSE(std::filesystem::exists(out)) << b.args;
  }
  EXPECT_EQ(run("table --St 1,2 --out " + temp_path("pendular_cli_bad.txt")).status, 2);
  EXPECT_EQ(run("collide --St 2 --v0 0.1").status, 2);
  EXPECT_EQ(run("collide --St 0").status, 2);
  EXPECT_EQ(run("collide --St inf").status, 2);
  EXPECT_EQ(run("collide --case /no/such/file.toml --St 2").status, 2);
  EXPECT_EQ(run("frobnicate").status, 2);
  // DEM settings
  for (const char* bad : {"--dt 0", "--dt -1e-8", "--stride 0", "--readout sometimes", "--scheme rk4"}) {
    const Result r = run(std::string("collide --St 5 --solver dem ") + bad);
    EXPECT_EQ(r.status, 2) << bad << "\n" << r.out;
  }
  EXPECT_NE(run("collide --St 5 --solver dem --dt 0").out.find("--dt = 0"), std::string::npos);
}

// Every output path is checked before the work: an unwritable file or folder, a folder where a
// file is wanted and a file where a folder is wanted exit 2 naming the option, the path and the
// reason, and leave nothing behind.
TEST(Cli, UnwritableOutputsAreRefusedBeforeTheWork) {
  const std::string file = temp_path("pendular_cli_plain_file");
  std::ofstream(file) << "x\n";
  const std::string data = clean_data("pendular_cli_outputs.csv");
  const std::string fresh = temp_path("pendular_cli_fresh_" + std::to_string(::getpid()));
  const Refusal cases[] = {
      {"table --St 1:5:4 --out /proc/pendular.h5", "--out /proc/pendular.h5: cannot create a file in /proc"},
      {"table --St 1:5:4 --out " + fresh + "/no/such/t.csv", "does not exist"},
      {"synthesize --design " + std::string(PENDULAR_SOURCE_DIR) + "/validation/designs/clean.toml --out /proc/d.csv",
       "--out /proc/d.csv: cannot create"},
      {"synthesize-track --preset stainless-steel-smooth --out /proc/t.csv", "--out /proc/t.csv: cannot create"},
      {"run --points 5 --out " + file, "a file of that name exists"},
      {"validate --out /proc/report", "--out /proc/report: the folder cannot be made"},
      {"fit --data " + data + " --param roughness --plot " + file, "--plot " + file + ": a file of that name exists"},
      {"discrepancy --data " + data + " --report " + file, "--report " + file + ": a file of that name exists"},
      {"sph " + std::string(PENDULAR_SOURCE_DIR) + "/cases/sph-seed.toml --v0 0.2 --out " + file,
       "a file of that name exists"},
  };
  for (const Refusal& b : cases) {
    const Result r = expect_refused(b);
    EXPECT_EQ(r.out.find("discrepancy: fitting"), std::string::npos) << "the analysis ran first: " << r.out;
  }
  EXPECT_FALSE(std::filesystem::exists(fresh));
  // a folder the command had to make is gone when the work fails
  const Result failed =
      run("fit --data " + temp_path("pendular_cli_no_such.csv") + " --param roughness --plot " + fresh);
  EXPECT_EQ(failed.status, 2);
  EXPECT_FALSE(std::filesystem::exists(fresh));
}

// Numbers that are not physics: each physical input has the range of real spheres, liquids and
// impacts, and an impact whose Hertz overlap would not be small against r* is refused with the
// speed where it would be; the fixed-step DEM must resolve the contact time.
TEST(Cli, UnphysicalValuesAreRefusedWithTheirRange) {
  const std::string P = "collide --preset stainless-steel-smooth ";
  const Refusal cases[] = {
      {P + "--v0 1e10", "--v0 = 10000000000 is out of range; allowed: impact speeds 1e-06 <= v0 <= 100 m/s"},
      {P + "--St 1e12", "--St = 1000000000000 (v0 = "},
      {P + "--St 1e-300", "--St = 1e-300 (v0 = "},
      {P + "--v0 30", "the Hertz overlap would reach"},
      {P + "--v0 0.2 --set sphere.youngs_modulus=1e-300", "sphere.youngs_modulus = 1e-300 is out of range"},
      {P + "--v0 0.2 --set sphere.youngs_modulus=1e300", "sphere.youngs_modulus = 1e+300 is out of range"},
      {P + "--v0 0.2 --set liquid.viscosity=1e30", "liquid.viscosity = 1e+30 is out of range"},
      {P + "--v0 0.2 --set liquid.viscosity=1e-300", "liquid.viscosity = 1e-300 is out of range"},
      {P + "--v0 0.2 --set sphere.radius=1e-9", "sphere.radius = 1e-09 is out of range"},
      {P + "--v0 0.2 --set sphere.density=1e6", "sphere.density = 1000000 is out of range"},
      {P + "--v0 0.2 --set model.glass_transition_pressure=1e-3", "model.glass_transition_pressure = 0.001"},
      {P + "--v0 0.2 --solver dem --dt 5e-5", "--dt = 5e-05 s resolves the Hertz contact (t_c = "},
      {"synthesize-track --preset stainless-steel-smooth --v0 1e9 --out " +
           temp_path("pendular_cli_unphysical_track.csv"),
       "--v0 = 1000000000 is out of range"},
      {"table --preset stainless-steel-smooth --v0 0.1,50 --out " + temp_path("pendular_cli_unphysical.csv"),
       "--v0 = 50: the Hertz overlap"},
  };
  for (const Refusal& b : cases) expect_refused(b);
  EXPECT_EQ(run(P + "--v0 20").status, 0);  // just inside the overlap limit (21.9 m/s for this pair)
}

// Work whose memory exceeds what the process may use is refused before it starts, with the
// estimate and the limit (here under an address-space limit of 2 GB, as `ulimit -v` sets it).
TEST(Cli, WorkBeyondTheMemoryIsRefusedBeforeItStarts) {
  const std::string out = temp_path("pendular_cli_too_big.csv");
  const std::string limited = "bash -c 'ulimit -v 2000000; " + std::string(PENDULAR_BIN) + " ";
  auto run_limited = [&](const std::string& args) {
    FILE* pipe = popen((limited + args + "' 2>&1").c_str(), "r");
    std::string text;
    std::array<char, 4096> buffer{};
    while (std::size_t n = fread(buffer.data(), 1, buffer.size(), pipe)) text.append(buffer.data(), n);
    return Result{WEXITSTATUS(pclose(pipe)), text};
  };
  const Result table = run_limited("table --preset stainless-steel-smooth --St 0.5:20:3000000 --out " + out);
  EXPECT_EQ(table.status, 2) << table.out;
  EXPECT_NE(table.out.find("--St: 3000000 points need about"), std::string::npos) << table.out;
  EXPECT_NE(table.out.find("allowed: at most"), std::string::npos) << table.out;
  const Result sph = run_limited(std::string("sph ") + PENDULAR_SOURCE_DIR +
                                 "/cases/sph-seed.toml --v0 0.2 --set sph.spacing=3e-7 --set sph.max_particles=1e9 "
                                 "--out " +
                                 temp_path("pendular_cli_too_big_sph"));
  EXPECT_EQ(sph.status, 2) << sph.out;
  EXPECT_NE(sph.out.find("GB this process may use"), std::string::npos) << sph.out;
  EXPECT_FALSE(std::filesystem::exists(out));
}

// Values a conversion would let through and options that would do nothing are refused, each
// naming the option: a negative seed (CLI11 alone wraps it to 2^64 - 1), frame counts beyond the
// stated limit, DEM options for another solver, an empty effect list, --fps for a time column,
// image times that do not advance, an image header OpenCV will not decode, a folder as a file.
TEST(Cli, ValuesThatWouldWrapOrDoNothingAreRefused) {
  const std::string track = temp_path("pendular_cli_time_track.csv");
  ASSERT_EQ(run("synthesize-track --preset stainless-steel-smooth --out " + track).status, 0);
  const std::string data = clean_data("pendular_cli_refused.csv");
  // a PNG whose header claims 100000 x 100000 pixels: refused with the reason, not OpenCV's assertion
  const std::string image = temp_path("pendular_cli_huge.png");
  {
    std::ofstream png(image, std::ios::binary);
    const unsigned char header[] = {// signature, IHDR (100000 x 100000, 8-bit grey), an IDAT, IEND
                                    0x89, 0x50, 0x4E, 0x47, 0x0D, 0x0A, 0x1A, 0x0A, 0x00, 0x00, 0x00, 0x0D, 0x49, 0x48,
                                    0x44, 0x52, 0x00, 0x01, 0x86, 0xA0, 0x00, 0x01, 0x86, 0xA0, 0x08, 0x00, 0x00, 0x00,
                                    0x00, 0x8D, 0x39, 0x54, 0x14, 0x00, 0x00, 0x00, 0x0B, 0x49, 0x44, 0x41, 0x54, 0x78,
                                    0x9C, 0x63, 0x60, 0x80, 0x01, 0x00, 0x00, 0x0A, 0x00, 0x01, 0x7F, 0x80, 0x74, 0x5E,
                                    0x00, 0x00, 0x00, 0x00, 0x49, 0x45, 0x4E, 0x44, 0xAE, 0x42, 0x60, 0x82};
    png.write(reinterpret_cast<const char*>(header), sizeof header);
  }
  const std::string out = temp_path("pendular_cli_refused_out.csv");
  const Refusal cases[] = {
      {"synthesize-track --preset stainless-steel-smooth --seed -1 --out " + out,
       "--seed: value \"-1\" is out of range"},
      {"synthesize --design " + std::string(PENDULAR_SOURCE_DIR) + "/validation/designs/clean.toml --seed -3 --out " +
           out,
       "--seed: value \"-3\""},
      {"synthesize-track --preset stainless-steel-smooth --frames-before -1 --out " + out, "--frames-before = -1"},
      {"synthesize-track --preset stainless-steel-smooth --frames-after 2000000000 --out " + out,
       "--frames-after = 2000000000 is out of range; allowed: 1 to 1000000"},
      {"collide --preset stainless-steel-smooth --v0 0.2 --dt 1e-8", "--dt applies to --solver dem only"},
      {"table --preset stainless-steel-smooth --St 1,2 --solver closed-form --stride 10 --out " + out,
       "--stride applies to --solver dem only"},
      {"critical --preset stainless-steel-smooth --scheme plain", "--scheme applies to --solver dem only"},
      {"discrepancy --quiet --data " + data + " --effects ''", "--effects = \"\" names no effect"},
      {"discrepancy --quiet --data " + data + " --seed -1", "--seed: value \"-1\""},
      {"track " + track + " --preset stainless-steel-smooth --fps 5000", "--fps = 5000 does nothing"},
      {"film " + image + " " + image + " --pixel-size 1e-5 --radius 0.0127 --times 0,0", "--times: value 2 (0)"},
      {"film " + image + " " + image + " --pixel-size 1e-5 --radius 0.0127 --times 3,1", "does not come after 3"},
      {"collide --v0 0.2 --case " + std::filesystem::temp_directory_path().string(), "is a folder, not a file"},
  };
  for (const Refusal& b : cases) expect_refused(b);
  EXPECT_FALSE(std::filesystem::exists(out));
  const Result r = run("film " + image + " --pixel-size 1e-5 --radius 0.0127");
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("film: " + image + " cannot be decoded"), std::string::npos) << r.out;
}

// `pendular sph`: a coarse run of the approach writes its folder (ParaView files, body table,
// summary with the reference cross-check); bad [sph] input exits 2 naming the field and writes
// nothing.
TEST(Cli, SphRunAndBadInput) {
  const std::string folder = (std::filesystem::temp_directory_path() / "pendular_cli_sph").string();
  std::filesystem::remove_all(folder);  // a folder: temp_path's remove() refuses a full one
  const std::string base = std::string("sph ") + PENDULAR_SOURCE_DIR + "/cases/sph-seed.toml --v0 0.205 --quiet";
  const Result r = run(
      base + " --set sph.stage=approach --set sph.spacing=21e-6 --set sph.stop_gap=3 --json --out " + folder, false);
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* key : {"case", "sph", "statistics", "final", "version", "stopped_by"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["stopped_by"], "stop_gap");
  // the film has slowed the sphere, and the reference solver (same truncated law) agrees to 2 %
  const double v = j["final"]["approach_speed"], v_ref = j["final"]["approach_speed_reference"];
  EXPECT_LT(v, 0.205);
  EXPECT_NEAR(v, v_ref, 0.02 * 0.205);
  for (const char* f : {"body.csv", "body.h5", "summary.json", "particles.pvd", "particles_0000.vtp"}) {
    EXPECT_TRUE(std::filesystem::exists(std::filesystem::path(folder) / f)) << f;
  }
  // the 3D quarter domain over a rough plane (prescribed approach): runs and writes the same files
  const std::string folder3 = (std::filesystem::temp_directory_path() / "pendular_cli_sph3d").string();
  std::filesystem::remove_all(folder3);
  const Result r3 = run(base +
                            " --set sph.geometry=rough-plane-3d --set sph.spacing=21e-6 --set sph.domain_radius=0.3e-3"
                            " --set sph.asperity_radius=30e-6 --set sph.asperity_pitch=120e-6 --set sph.stop_gap=7.5"
                            " --set sph.motion=prescribed --set sph.stage=approach --json --out " +
                            folder3,
                        false);
  ASSERT_EQ(r3.status, 0) << r3.out;
  const auto j3 = nlohmann::json::parse(r3.out);
  EXPECT_EQ(j3["stopped_by"], "stop_gap");
  EXPECT_GT(j3["final"]["force_sph"].get<double>(), 0.0);  // the film resists the approach
  EXPECT_TRUE(std::filesystem::exists(std::filesystem::path(folder3) / "particles.pvd"));
  const std::string bad_folder = (std::filesystem::temp_directory_path() / "pendular_cli_sph_bad").string();
  std::filesystem::remove_all(bad_folder);
  struct Bad {
    std::string set;
    std::string needle;
  };
  for (const Bad& b :
       {Bad{"sph.spacing=1e-4", "sph.spacing = 0.0001"}, Bad{"sph.typo=1", "sph.typo"},
        Bad{"sph.geometry=cube", "sph.geometry"}, Bad{"sph.c0_factor=30", "sph.c0_factor = 30"},
        Bad{"target.radius=0.01", "equal spheres"},
        Bad{"sph.asperity_radius=2e-5", "rough-plane-3d"},  // asperities need the 3D geometry
        Bad{"sph.geometry=rough-plane-3d --set sph.stage=approach --set sph.asperity_radius=1e-3",
            "sph.asperity_radius = 0.001"},
        Bad{"sph.stage=bounce", "sph.stage"}, Bad{"sph.thin_film_gap=3", "sph.thin_film_gap = 3"},
        Bad{"sph.cavitation_pressure=5", "sph.cavitation_pressure = 5"}, Bad{"sph.threads=-1", "sph.threads = -1"},
        Bad{"sph.motion=prescribed", "sph.stage"}, Bad{"sph.end_time=-1", "sph.end_time = -1"},
        Bad{"sph.cfl=0.4", "sph.cfl = 0.4"}, Bad{"sph.cfl=0", "sph.cfl = 0"},
        Bad{"sph.viscous_factor=0.1", "sph.viscous_factor = 0.1"},
        Bad{"sph.viscous_factor=0", "sph.viscous_factor = 0"}, Bad{"sph.mass_scaling=volume", "sph.mass_scaling"},
        Bad{"sph.parting_floor=0.5", "sph.parting_floor = 0.5"}, Bad{"sph.parting_floor=0", "sph.parting_floor = 0"},
        // stiffness kept: C0 / sqrt(k) = 600 / 10 v0 would be below the film's flow speed
        Bad{"sph.density_scale=100", "sph.density_scale = 100"},
        Bad{"sph.geometry=rough-plane-3d", "approach stage only"},
        Bad{"sph.ring_radius=1e-6 --set sph.ring_pitch=1e-4", "sph.ring_radius = 1e-06"},
        Bad{"sph.ring_radius=3e-5 --set sph.ring_pitch=4e-5", "sph.ring_pitch = 4e-05"},
        Bad{"sph.ring_radius=3e-5 --set sph.ring_pitch=1e-4 --set sph.start=lubrication", "sph.start"},
        // resources are estimated and refused before anything is allocated
        Bad{"sph.spacing=1e-7", "sph.max_particles"}, Bad{"sph.spacing=1e-12", "particles"}}) {
    const Result bad = run(base + " --set " + b.set + " --out " + bad_folder);
    EXPECT_EQ(bad.status, 2) << b.set << "\n" << bad.out;
    EXPECT_NE(bad.out.find(b.needle), std::string::npos) << b.set << "\n" << bad.out;
    EXPECT_FALSE(std::filesystem::exists(bad_folder)) << b.set;
  }
}

// `pendular sph` through the whole collision (the default stage) at a coarse spacing: the sphere
// reaches solid contact and rebounds, e is read at the film's exit, and the reference solver on the
// matched models is reported beside it. Figures at 28 um: e = 0.438, peak 6.3 MPa.
TEST(Cli, SphCollisionGivesE) {
  const std::string folder = (std::filesystem::temp_directory_path() / "pendular_cli_sph_collision").string();
  std::filesystem::remove_all(folder);
  const Result r = run(std::string("sph ") + PENDULAR_SOURCE_DIR +
                           "/cases/sph-seed.toml --v0 0.205 --quiet --json --set sph.spacing=28e-6 --out " + folder,
                       false);
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["outcome"], "rebound");
  EXPECT_EQ(j["stopped_by"], "film exit");
  const double e = j["e"];
  EXPECT_GT(e, 0.2);                                 // the film took energy: below e_dry = 0.9 ...
  EXPECT_LT(e, 0.9);                                 // ... and the sphere came back
  EXPECT_GT(j["peak_pressure"].get<double>(), 1e6);  // MPa in the squeezed film
  EXPECT_LT(j["closest_gap"].get<double>(), 0.0);    // solid contact (Hertz overlap)
  EXPECT_GT(j["removed_thin_film"].get<double>(), 0.0);
  for (const char* model : {"case", "rigid_film", "constant_at_thin_film_gap", "glass_transition_at_peak_pressure",
                            "glass_transition_at_peak_centre_pressure"}) {
    EXPECT_TRUE(j["reference"].contains(model)) << model;
  }
  EXPECT_EQ(j["reference"]["rigid_film"]["outcome"], "agglomerated");  // the incompressible film stops it
  // at the film's exit the fluid carries almost no pressure, so the last step is the Courant limit
  // cfl h / (C0 + |v|) at C0: an outlet particle's density, which continuity lets drift while
  // its pressure is held at 0, must not set it (it did: 0.88 of the limit here, a third at 10 um);
  // |v| at the exit is a few v0, 3 % of the sound speed C0 / sqrt(k) (0.969 of the limit measured)
  const double cfl = j["sph"]["cfl"];
  EXPECT_EQ(cfl, 0.3);
  const double courant_at_c0 = cfl * 1.3 * 28e-6 / j["sph"]["c0"].get<double>();
  EXPECT_GT(j["statistics"]["last_dt_limits"]["acoustic"].get<double>(), 0.95 * courant_at_c0);
  // a given end time that cuts the separation leaves the outcome open: no e, not "agglomerated"
  // (the default end time bounds only the approach and contact; a parting pair runs on to h0)
  // (at 28 um the contact ends at 0.38 of the exit time, 1.1 of 3.0 ms: 0.6 of it is in the separation)
  const double cut = 0.6 * j["final"]["t"].get<double>();
  const Result cut_run = run(std::string("sph ") + PENDULAR_SOURCE_DIR +
                                 "/cases/sph-seed.toml --v0 0.205 --quiet --json --set sph.spacing=28e-6 "
                                 "--set sph.end_time=" +
                                 std::to_string(cut) + " --out " + folder + "_cut",
                             false);
  ASSERT_EQ(cut_run.status, 0) << cut_run.out;
  const auto cut_json = nlohmann::json::parse(cut_run.out);
  EXPECT_EQ(cut_json["outcome"], "separating");
  EXPECT_EQ(cut_json["stopped_by"], "end_time");
  EXPECT_TRUE(cut_json["e"].is_null());
  // the fluid entering a wall is detected and fails the run (exit 1) rather than giving an e
  const Result keep = run(std::string("sph ") + PENDULAR_SOURCE_DIR +
                          "/cases/sph-seed.toml --v0 0.205 --quiet --set sph.spacing=28e-6 --set sph.thin_film=keep "
                          "--out " +
                          folder + "_keep");
  EXPECT_EQ(keep.status, 1) << keep.out;
  EXPECT_NE(keep.out.find("inside the sphere"), std::string::npos) << keep.out;
}

// The text summary says why a matched reference has no e: at v0 = 1 m/s (St = 15) the
// compressible film cannot stop the pair and reaches the contact gap (the film has no contact
// law). The text printer once read that reference's null e as a number and failed the run.
TEST(Cli, SphTextSaysWhyAReferenceHasNoE) {
  const std::string folder = (std::filesystem::temp_directory_path() / "pendular_cli_sph_no_e").string();
  std::filesystem::remove_all(folder);
  const Result r =
      run(std::string("sph ") + PENDULAR_SOURCE_DIR +
          "/cases/sph-seed.toml --v0 1 --quiet --set sph.spacing=28e-6 --set sph.threads=1 --out " + folder);
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("reference, compressible_film: contact, no e"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("e = "), std::string::npos) << r.out;  // the SPH's own e is printed
  EXPECT_TRUE(std::filesystem::exists(std::filesystem::path(folder) / "summary.json"));
}

// A film that stops the pair before contact (v0 = 0.02 m/s, St = 0.3: the rigid film stops it at a
// gap of 93.5 um, 3.3 spacings): the approach creeps on ever slower, and the run ends in arrest
// (below 1e-3 v0 for a tenth of a film crossing), agglomerated, long before the default end time
// of 168 ms. Where the SPH resolves the film it is the compressible Reynolds film of its own fluid:
// at C0 = 1900 v0 = 38 m/s the pair stops at 94.9 um against that film's 95.1 um (the rigid one's
// 93.5); at the seed's 600 v0 (rho0 C0^2 = 0.14 MPa, the film's 38 kPa compress the liquid by
// 17 %) at 103.9 um against 103.9 um, the rigid film 10 % off. Within 1 % (0.3 % measured). The
// compressed liquid then sends the pair back (the film: at up to 0.04 v0) and holds it: at 600 v0
// the run ends as a slow parting (0.006 v0), at 1900 v0 it barely parts and arrests.
TEST(Cli, SphFilmThatStopsThePairEndsInArrest) {
  for (const char* c0 : {"1900", "600"}) {
    const bool soft = std::string(c0) == "600";
    const std::string folder =
        (std::filesystem::temp_directory_path() / (std::string("pendular_cli_sph_arrest_") + c0)).string();
    std::filesystem::remove_all(folder);
    const Result r = run(std::string("sph ") + PENDULAR_SOURCE_DIR +
                             "/cases/sph-seed.toml --v0 0.02 --quiet --json --set sph.spacing=28e-6 --set "
                             "sph.threads=1 --set sph.c0_factor=" +
                             c0 + " --out " + folder,
                         false);
    ASSERT_EQ(r.status, 0) << r.out;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["outcome"], "agglomerated") << c0;
    EXPECT_EQ(j["stopped_by"], soft ? "slow parting" : "arrest") << c0;
    EXPECT_EQ(j["e"].get<double>(), 0.0) << c0;
    EXPECT_LT(j["final"]["t"].get<double>(), 0.2 * j["sph"]["end_time"].get<double>()) << c0;
    EXPECT_LT(std::abs(j["final"]["approach_speed"].get<double>()), (soft ? 1e-2 : 1e-3) * 0.02) << c0;
    EXPECT_EQ(j["reference"]["rigid_film"]["outcome"], "agglomerated") << c0;
    const auto& film = j["reference"]["compressible_film"];
    EXPECT_EQ(film["outcome"], "agglomerated") << c0;
    const double gap = j["closest_gap"], film_gap = film["closest_gap"],
                 rigid_gap = j["reference"]["rigid_film"]["closest_gap"];
    EXPECT_NEAR(gap, film_gap, 0.01 * film_gap) << c0;
    EXPECT_LT(std::abs(gap - film_gap), std::abs(gap - rigid_gap)) << c0;
  }
}

// A pair that leaves contact too slowly to leave the film: at 28 um the film slows the pair to
// about 0.53 v0, and an instantaneous contact with e_dry = 0.015 sends it back at 0.008 v0. Slower
// than the parting floor (0.01 v0), out of contact and slowing for a tenth of a crossing, it is
// agglomerated with e below the floor (at 1.5 ms, e_bound 0.0094); with the floor at the arrest
// speed the film arrests it all the same, at 5.1 ms and a gap of 3.7 um.
TEST(Cli, SphSlowPartingIsAgglomerated) {
  const std::string folder = (std::filesystem::temp_directory_path() / "pendular_cli_sph_slow").string();
  const std::string base = std::string("sph ") + PENDULAR_SOURCE_DIR +
                           "/cases/sph-seed.toml --v0 0.205 --quiet --json --set sph.spacing=28e-6 --set "
                           "sph.threads=1 --set model.contact=instantaneous --set sphere.restitution_dry=0.015 --out " +
                           folder;
  std::filesystem::remove_all(folder);
  const Result r = run(base, false);
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["outcome"], "agglomerated");
  EXPECT_EQ(j["stopped_by"], "slow parting");
  EXPECT_EQ(j["e"].get<double>(), 0.0);
  EXPECT_GT(j["e_bound"].get<double>(), 1e-3);
  EXPECT_LT(j["e_bound"].get<double>(), 0.01);
  EXPECT_GT(j["final"]["gap"].get<double>(), 0.0);  // out of contact
  std::filesystem::remove_all(folder);
  const Result plain = run(base + " --set sph.parting_floor=0.001", false);
  ASSERT_EQ(plain.status, 0) << plain.out;
  const auto k = nlohmann::json::parse(plain.out);
  EXPECT_EQ(k["outcome"], "agglomerated");
  EXPECT_EQ(k["stopped_by"], "arrest");
  EXPECT_TRUE(k["e_bound"].is_null());
  EXPECT_GT(k["final"]["t"].get<double>(), j["final"]["t"].get<double>());
}

// The time step and the mass scaling do not set e. The seed pair at 28 um with the real liquid
// (k = 1, where the viscous limit sets the step): halving the viscous factor moves e by 2e-4
// (0.43667 / 0.43647 at 0.08 / 0.05 before the floor on the viscous term's K, 0.43655 at 0.08 with
// it; 0.125, the plain Morris operator's limit, gave 0.4241, and 0.10 leaked at 20 um, so the key
// stops at 0.09); the fluid ten times denser at the film's stiffness (k = 10, C0 / sqrt(10)) gives
// 0.43781 (0.43774 before the floor); at C0 itself (the film ten times stiffer) 0.43409 (before).
// sph-study's fit of e against k carries denser runs to the real liquid.
TEST(Cli, SphDensityScaleAndViscousStepLeaveEUnchanged) {
  const std::string folder = (std::filesystem::temp_directory_path() / "pendular_cli_sph_k").string();
  auto run_with = [&](const std::string& set) {
    std::filesystem::remove_all(folder);
    const Result r =
        run(std::string("sph ") + PENDULAR_SOURCE_DIR +
                "/cases/sph-seed.toml --v0 0.205 --quiet --json --set sph.spacing=28e-6 --set sph.threads=1 " + set +
                " --out " + folder,
            false);
    EXPECT_EQ(r.status, 0) << set << "\n" << r.out;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["outcome"], "rebound") << set;
    return j;
  };
  const double real_liquid = run_with("--set sph.density_scale=1")["e"];
  const double finer_step = run_with("--set sph.density_scale=1 --set sph.viscous_factor=0.05")["e"];
  const auto scaled = run_with("--set sph.density_scale=10");
  EXPECT_NEAR(finer_step, real_liquid, 1e-3);                 // converged in time: 2e-4 measured, 0.0126 at 0.125
  EXPECT_NEAR(scaled["e"].get<double>(), real_liquid, 5e-3);  // the mass scaling's allowance (1.1e-3 here)
  // the stiffness kept: the sound speed is C0 / sqrt(k), to rounding
  EXPECT_NEAR(scaled["sph"]["c0"].get<double>(), 600.0 * 0.205 / std::sqrt(10.0), 1e-12);
  const auto stiffer = run_with("--set sph.density_scale=10 --set sph.mass_scaling=sound-speed");
  EXPECT_NEAR(stiffer["sph"]["c0"].get<double>(), 600.0 * 0.205, 1e-12);
  EXPECT_NEAR(stiffer["e"].get<double>(), real_liquid, 5e-3);  // 2.6e-3 here; +0.012 at 10 um (docs/sph.md)
  // the peak pressure is the squeezed film's, where the gap is thin (27.8 um, one spacing, in both);
  // the parting film's particle spikes (45.9 MPa at a 62 um gap in the stiffer film) are reported apart
  for (const auto* j : {&scaled, &stiffer}) EXPECT_LT((*j)["peak_pressure_gap"].get<double>(), 2.0 * 28e-6);
  EXPECT_GT(stiffer["peak_exit_pressure"].get<double>(), stiffer["peak_pressure"].get<double>());
  // runs at k = 10, 20, 30 carried to the real liquid by e linear in k: its e within the fit's
  // stated uncertainty (0.43551 +- 0.0025 against 0.43655 here: the line overstates k's effect at
  // this coarse spacing; at 10 and 15 um it is within 1.4e-4, docs/sph.md)
  auto study_at_28um = [&](const std::string& args) {
    std::filesystem::remove_all(folder);
    const Result r = run(std::string("sph-study ") + PENDULAR_SOURCE_DIR +
                             "/cases/sph-seed.toml --v0 0.205 --quiet --json --spacings 28e-6 --set sph.threads=1 " +
                             args + " --out " + folder,
                         false);
    EXPECT_EQ(r.status, 0) << r.out;
    return nlohmann::json::parse(r.out);
  };
  const auto fits = study_at_28um("--density-scales 10,20,30")["density_scale_fits"];
  ASSERT_EQ(fits.size(), 1u);
  EXPECT_EQ(fits[0]["density_scales"], nlohmann::json::array({10.0, 20.0, 30.0}));
  EXPECT_NEAR(fits[0]["e"][0].get<double>(), scaled["e"].get<double>(), 1e-12);  // the same run as above
  EXPECT_TRUE(fits[0]["linearity_checked"].get<bool>());
  EXPECT_GT(fits[0]["slope"].get<double>(), 0.0);  // the denser fluid's inertia raises e
  // the film's Reynolds number k rho v0 h0 / mu at k = 30, well below one (the fit's assumption)
  EXPECT_NEAR(fits[0]["reynolds_number_at_largest_k"].get<double>(), 30.0 * 970.0 * 0.205 * 168e-6 / 3.0, 1e-12);
  EXPECT_LE(std::abs(fits[0]["e_at_real_density"].get<double>() - real_liquid), fits[0]["sigma"].get<double>());
  // with C0 kept k also stiffens the film: e is not linear in k, and there is no fit
  EXPECT_TRUE(study_at_28um("--density-scales 10,20 --set sph.mass_scaling=sound-speed")["density_scale_fits"].empty());
}

// The 3D rough pair through the collision, both alignments, on a small domain (0.45 mm) at a coarse
// spacing with asperities it resolves (r_m = 60 um = 1.7 spacings; at r_m ~ dx the fluid passes
// through them and the wall check fails the run): the spheres touch on the tips (the surface gap
// reaches 2 r_m central, r_m interlocking) and rebound with e below e_dry; the flow sections are
// drawn; the reference reports h_min at the tips' contact. Figures (36 um, C0 300 v0, k 10): e 0.658
// central, 0.652 interlocking (a small domain holds little film).
TEST(Cli, SphRoughPairCollision) {
  for (const std::string alignment : {"central", "interlocking"}) {
    const std::string folder =
        (std::filesystem::temp_directory_path() / ("pendular_cli_sph_rough_" + alignment)).string();
    std::filesystem::remove_all(folder);
    const Result r = run(std::string("sph ") + PENDULAR_SOURCE_DIR +
                             "/cases/sph-rough-3d.toml --v0 0.288 --quiet --json --set sph.spacing=36e-6 "
                             "--set sph.domain_radius=0.45e-3 --set sph.c0_factor=300 --set sph.density_scale=10 "
                             "--set sph.asperity_radius=60e-6 --set sph.asperity_pitch=180e-6 --set sph.alignment=\"" +
                             alignment + "\" --out " + folder,
                         false);
    ASSERT_EQ(r.status, 0) << alignment << "\n" << r.out;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["outcome"], "rebound") << alignment;
    EXPECT_EQ(j["stopped_by"], "film exit") << alignment;
    EXPECT_LT(j["e"].get<double>(), 0.66) << alignment;  // the film took energy: below e_dry ...
    EXPECT_GT(j["e"].get<double>(), 0.3) << alignment;   // ... on this small domain not much
    const double tips = (alignment == "central" ? 2.0 : 1.0) * 60e-6;
    EXPECT_LT(j["closest_gap"].get<double>(), tips) << alignment;  // the tips touched
    EXPECT_GT(j["max_overlap"].get<double>(), 0.0) << alignment;
    EXPECT_EQ(j["sph"]["alignment"], alignment);
    EXPECT_DOUBLE_EQ(j["reference"]["constant_at_tip_contact"]["roughness"].get<double>(), tips);
    for (const char* f : {"sph_flow.png", "flow_0_plan.csv", "flow_2_section.csv", "body.csv", "particles.pvd"}) {
      EXPECT_TRUE(std::filesystem::exists(std::filesystem::path(folder) / f)) << alignment << " " << f;
    }
  }
  const std::string base = std::string("sph ") + PENDULAR_SOURCE_DIR + "/cases/sph-rough-3d.toml --v0 0.288 --quiet";
  const std::string bad_folder = (std::filesystem::temp_directory_path() / "pendular_cli_sph_rough_bad").string();
  std::filesystem::remove_all(bad_folder);
  for (const auto& [set, needle] : std::vector<std::pair<std::string, std::string>>{
           {"sph.alignment=sideways", "sph.alignment"},
           {"sph.geometry=sphere-sphere", "sph.alignment = \"central\" needs geometry"},
           {"sph.spacing=30e-6 --set sph.asperity_radius=2e-5", "sph.asperity_radius = 2e-05"},  // below 0.75 spacings
           {"sph.alignment=interlocking --set sph.asperity_pitch=8e-5", "sph.asperity_pitch = 8e-05"},
           {"sph.stage=approach", "rough-plane-3d"}}) {
    const Result bad = run(base + " --set " + set + " --out " + bad_folder);
    EXPECT_EQ(bad.status, 2) << set << "\n" << bad.out;
    EXPECT_NE(bad.out.find(needle), std::string::npos) << set << "\n" << bad.out;
    EXPECT_FALSE(std::filesystem::exists(bad_folder)) << set;
  }
}

/// A pressure-field frame: its metadata (the "# metadata: {...}" line) and its largest fluid
/// pressure [Pa].
struct Frame {
  nlohmann::json meta;
  double max_fluid_pressure = -1e300;
};
Frame read_frame(const std::filesystem::path& file) {
  Frame f;
  std::ifstream in(file);
  bool header_seen = false;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("# metadata: ", 0) == 0) f.meta = nlohmann::json::parse(line.substr(12));
    if (line.empty() || line[0] == '#') continue;
    if (!header_seen) {  // r,z,pressure,owner
      header_seen = true;
      continue;
    }
    std::array<double, 4> v{};
    std::istringstream row(line);
    for (double& x : v) {
      row >> x;
      row.ignore(1);
    }
    if (v[3] < 0.0) f.max_fluid_pressure = std::max(f.max_fluid_pressure, v[2]);
  }
  return f;
}

// `pendular sph-study`: two spacings, the table, the extrapolation and the plots.
TEST(Cli, SphStudy) {
  const std::string folder = (std::filesystem::temp_directory_path() / "pendular_cli_sph_study").string();
  std::filesystem::remove_all(folder);
  const std::string base = std::string("sph-study ") + PENDULAR_SOURCE_DIR + "/cases/sph-seed.toml --v0 0.205 --quiet";
  const Result r = run(base + " --spacings 28e-6,25e-6 --json --out " + folder, false);
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["runs"].size(), 2u);
  for (const auto& run : j["runs"]) {
    for (const char* key : {"spacing", "c0_factor", "density_scale", "e", "outcome", "peak_pressure", "wall_s"}) {
      EXPECT_TRUE(run.contains(key)) << key;
    }
    EXPECT_EQ(run["outcome"], "rebound");
  }
  // e falls as the film is resolved further (0.438 at 28 um)
  EXPECT_LT(j["runs"][1]["e"].get<double>(), j["runs"][0]["e"].get<double>());
  ASSERT_TRUE(j["e_extrapolated"].is_number());
  EXPECT_GT(j["e_extrapolated_sigma"].get<double>(), 0.0);
  EXPECT_TRUE(j["reference"].contains("case"));
  for (const char* f : {"study.csv", "study.h5", "study.json", "sph_e.gp", "sph_pressure.gp", "sph_fields.gp",
                        "runs/sph_dx28um_c600_k10/frame_4.csv"}) {
    EXPECT_TRUE(std::filesystem::exists(std::filesystem::path(folder) / f)) << f;
  }
  // the field frames are the run's own moments (h0 = 168 um): half the gap on the approach, the
  // first solid contact, the squeezed film's peak (the run's peak_pressure, the same particle),
  // and the separation past 0.2 and 0.6 h0 (within the step's travel, under 1 um at 0.1 m/s)
  const double h0 = 168e-6;
  const std::filesystem::path frames = std::filesystem::path(folder) / "runs/sph_dx28um_c600_k10";
  const Frame half = read_frame(frames / "frame_0.csv"), contact = read_frame(frames / "frame_1.csv"),
              peak = read_frame(frames / "frame_2.csv"), parting = read_frame(frames / "frame_3.csv"),
              leaving = read_frame(frames / "frame_4.csv");
  EXPECT_EQ(half.meta["moment"], "half gap");
  EXPECT_NEAR(half.meta["gap"].get<double>(), 0.5 * h0, 1e-6);
  EXPECT_EQ(contact.meta["moment"], "contact");
  EXPECT_LE(contact.meta["gap"].get<double>(), 0.0);
  EXPECT_EQ(peak.meta["moment"], "peak pressure");
  EXPECT_EQ(peak.max_fluid_pressure, j["runs"][0]["peak_pressure"].get<double>());
  EXPECT_NEAR(parting.meta["gap"].get<double>(), 0.2 * h0 + 0.5e-6, 0.5e-6);
  EXPECT_NEAR(leaving.meta["gap"].get<double>(), 0.6 * h0 + 0.5e-6, 0.5e-6);
  EXPECT_LT(contact.meta["t"].get<double>(), parting.meta["t"].get<double>());
  // the analysis again from the folder alone gives the same figures
  const Result again = run("sph-study --reanalyse " + folder + " --json", false);
  ASSERT_EQ(again.status, 0) << again.out;
  const auto j2 = nlohmann::json::parse(again.out);
  EXPECT_EQ(j2["e_extrapolated"], j["e_extrapolated"]);
  EXPECT_EQ(j2["e_extrapolated_sigma"], j["e_extrapolated_sigma"]);
  EXPECT_EQ(j2["runs"].size(), 2u);
  // a finish that failed after study.csv (no study.json): the runs' own summaries give the same
  std::filesystem::remove(std::filesystem::path(folder) / "study.json");
  const Result from_runs = run("sph-study --reanalyse " + folder + " --json", false);
  ASSERT_EQ(from_runs.status, 0) << from_runs.out;
  EXPECT_EQ(nlohmann::json::parse(from_runs.out)["e_extrapolated"], j["e_extrapolated"]);
  EXPECT_EQ(run("sph-study --reanalyse " + folder + "_missing").status, 2);
  const std::string bad_folder = folder + "_bad";
  std::filesystem::remove_all(bad_folder);
  for (const std::string bad : {" --spacings 28e-6,28e-6", " --spacings 1e-3", " --spacings 28e-6 --c0-factors 50",
                                " --spacings 28e-6 --density-scales -1", " --spacings 28e-6 --geometry cube"}) {
    const Result b = run(base + bad + " --out " + bad_folder);
    EXPECT_EQ(b.status, 2) << bad << "\n" << b.out;
    EXPECT_FALSE(std::filesystem::exists(bad_folder)) << bad;
  }
}

// `pendular synthesize`: a design becomes measured-data CSV that `fit` reads; bad input exits 2
// and writes nothing.
TEST(Cli, SynthesizeAndFit) {
  const auto dir = std::filesystem::temp_directory_path();
  const std::string design = (dir / "pendular_cli_design.toml").string();
  std::ofstream(design)
      << "seed = 5\n[noise]\nfps = 5000\nsigma_x = 50e-6\n[truth]\nglass_transition_pressure = 2e7\n"
         "[[series]]\nname = \"a\"\npreset = \"stainless-steel-smooth\"\nv0 = [0.1, 0.6]\npoints = 8\n";
  const std::string out = temp_path("pendular_cli_syn.csv");
  const auto j = json_of("synthesize --design " + design + " --out " + out);
  EXPECT_EQ(j["rows"], 8);
  const auto fit = json_of("fit --data " + out + " --param glass_transition_pressure");
  EXPECT_GT(fit["value"].get<double>(), 1e7);  // the truth's 20 MPa, not the default 9 MPa
  const std::string bad = temp_path("pendular_cli_syn_bad.csv");
  const Result r = run("synthesize --design " + design + " --out " + bad + " --set model.effects.magic=1");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.out.find("model.effects.magic"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(bad));
  EXPECT_EQ(run("synthesize --design " + design + " --out " + temp_path("pendular_cli_syn.txt")).status, 2);
}

TEST(Cli, HostileSeriesNamesFitAndPlot) {
  // a series name with a comma, quotes, a gnuplot quote and a line break: synthesize writes it
  // quoted, fit reads it back and its plot's key shows it
  const auto dir = std::filesystem::temp_directory_path();
  const std::string design = (dir / "pendular_cli_hostile.toml").string();
  std::ofstream(design) << "seed = 5\n[noise]\nfps = 5000\nsigma_x = 50e-6\n"
                           "[[series]]\nname = \"a,b \\\"q\\\" it's\"\npreset = \"stainless-steel-smooth\"\nv0 = [0.2, "
                           "0.6]\npoints = 6\n"
                           "[[series]]\nname = \"#two\\nlines\"\npreset = \"stainless-steel-smooth\"\nv0 = [0.2, "
                           "0.6]\npoints = 6\n";
  const std::string out = temp_path("pendular_cli_hostile.csv");
  ASSERT_EQ(json_of("synthesize --design " + design + " --out " + out)["rows"], 12);
  const std::string plot = temp_path("pendular_cli_hostile_plot_" + std::to_string(::getpid()));
  const Result r = run("fit --data " + out + " --param glass_transition_pressure --per-series --plot " + plot);
  ASSERT_EQ(r.status, 0) << r.out;
  if (std::system("command -v gnuplot > /dev/null") == 0) {
    EXPECT_GT(std::filesystem::file_size(std::filesystem::path(plot) / "fit.png"), 1000u);  // not an empty image
  }
  std::ifstream script(std::filesystem::path(plot) / "fit.gp");
  const std::string text((std::istreambuf_iterator<char>(script)), std::istreambuf_iterator<char>());
  // each series' title: its name quoted for gnuplot, then its own fitted P_gt with its error
  EXPECT_NE(text.find("title 'a,b \"q\" it''s: P_gt = "), std::string::npos) << text;
  EXPECT_NE(text.find("title '#two lines: P_gt = "), std::string::npos) << text;
  EXPECT_NE(text.find(" MPa, χ²/dof = "), std::string::npos) << text;
}

TEST(Cli, DiscrepancyJsonKeysAndReport) {
  const std::string data = clean_data("pendular_cli_disc.csv");
  const std::string report = temp_path("pendular_cli_disc_report_" + std::to_string(::getpid()));
  std::error_code ignored;
  std::filesystem::remove_all(report, ignored);
  const auto j = json_of("discrepancy --quiet --no-gp --data " + data + " --report " + report);
  for (const char* key : {"decision", "effect", "effects", "remaining_discrepancy", "candidates", "gap_before",
                          "gap_after", "gap_gp", "gap_in_sample", "fitted", "provenance", "confusion"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_TRUE(j["fitted"].contains("gof_p_low"));
  // clean data: nothing remains unexplained, and the held-out gaps are out of sample (three series)
  EXPECT_FALSE(j["remaining_discrepancy"].get<bool>());
  EXPECT_FALSE(j["gap_in_sample"].get<bool>());
  EXPECT_EQ(j["candidates"].size(), 8u);
  EXPECT_TRUE(j["candidates"][0].contains("id"));
  EXPECT_EQ(j["provenance"]["data_sha256"].get<std::string>().size(), 64u);
  EXPECT_TRUE(std::filesystem::exists(report + "/report.md"));
  EXPECT_TRUE(std::filesystem::exists(report + "/report.json"));
  for (const char* f : {"/e_st.gp", "/points.csv", "/curves.csv"})
    EXPECT_TRUE(std::filesystem::exists(report + f)) << f;
  if (std::system("command -v gnuplot >/dev/null 2>&1") == 0) {
    EXPECT_TRUE(std::filesystem::exists(report + "/e_st.png"));
    EXPECT_TRUE(std::filesystem::exists(report + "/residuals.png"));
  }
}

TEST(Cli, DiscrepancyBadInput) {
  const std::string data = clean_data("pendular_cli_disc_bad.csv");
  const std::string report = temp_path("pendular_cli_disc_bad_report_" + std::to_string(::getpid()));
  std::error_code ignored;
  std::filesystem::remove_all(report, ignored);
  const Result unknown = run("discrepancy --data " + data + " --effects roughness,colour --report " + report);
  EXPECT_EQ(unknown.status, 2);
  EXPECT_NE(unknown.out.find("\"colour\" is not a known effect id"), std::string::npos) << unknown.out;
  // a file cut to 4 points: too few to fit
  std::ifstream in(data);
  std::string line, text;
  int rows = 0;
  while (std::getline(in, line)) {
    const bool row = !line.empty() && line[0] != '#' && line.rfind("series", 0) != 0;
    if (row && ++rows > 4) break;
    text += line + "\n";
  }
  const std::string few = temp_path("pendular_cli_disc_few.csv");
  std::ofstream(few) << text;
  const Result too_few = run("discrepancy --data " + few + " --report " + report);
  EXPECT_EQ(too_few.status, 2);
  EXPECT_NE(too_few.out.find("too few"), std::string::npos) << too_few.out;
  // one series at a single speed and e
  std::ifstream again(data);
  std::string flat;
  std::vector<std::string> header;
  auto cells_of = [](const std::string& row) {
    std::vector<std::string> cells;
    std::stringstream ss(row);
    for (std::string cell; std::getline(ss, cell, ',');) cells.push_back(cell);
    return cells;
  };
  const std::map<std::string, std::string> fixed = {
      {"v0", "0.3"}, {"v0_sigma", "0.0056"}, {"e", "0.5"}, {"e_sigma", "0.02"}};
  while (std::getline(again, line)) {
    if (!line.empty() && line[0] != '#' && line.rfind("series", 0) == 0) header = cells_of(line);
    if (!line.empty() && line[0] != '#' && line.rfind("ss,", 0) == 0) {
      std::vector<std::string> cells = cells_of(line);
      std::string row;
      for (std::size_t k = 0; k < cells.size(); ++k) {
        const auto it = fixed.find(header.at(k));
        row += (k ? "," : "") + (it != fixed.end() ? it->second : cells[k]);
      }
      line = row;
    }
    flat += line + "\n";
  }
  const std::string same = temp_path("pendular_cli_disc_flat.csv");
  std::ofstream(same) << flat;
  const Result no_variation = run("discrepancy --data " + same + " --report " + report);
  EXPECT_EQ(no_variation.status, 2);
  EXPECT_NE(no_variation.out.find("series ss has"), std::string::npos) << no_variation.out;
  EXPECT_FALSE(std::filesystem::exists(report));
}

// `pendular compare` on a synthetic integrator of known error: e = e_ref + C dt^p at two impacts
// (orders 1 and 2), one row without dt, one row at the reference's own accuracy.
TEST(Cli, CompareRecoversTheErrorsAndOrdersOfAKnownIntegrator) {
  const std::string preset = "--preset chrome-steel-14um --set model.min_separation=constant";
  const double e3 = json_of("collide " + preset + " --St 3.5")["e"];
  const double e9 = json_of("collide " + preset + " --v0 0.6")["e"];
  const std::string data = temp_path("pendular_compare.csv");
  {
    std::ofstream f(data);
    f << "# an integrator's results\nv0,e,dt,label\n";
    f << std::setprecision(17);
    for (double dt : {4e-7, 2e-7, 1e-7, 5e-8}) f << 0.6 << "," << e9 + 2e4 * dt << "," << dt << ",first\n";
  }
  // the same impact given as St in a second file, order 2, and a point too close to tell
  const std::string by_st = temp_path("pendular_compare_st.csv");
  {
    std::ofstream f(by_st);
    f << std::setprecision(17) << "St,e,dt\n";
    for (double dt : {1e-6, 5e-7, 2.5e-7}) f << 3.5 << "," << e3 - 5e9 * dt * dt << "," << dt << "\n";
    f << 3.5 << "," << e3 + 1e-12 << "," << 1e-9 << "\n";
    f << 3.5 << "," << e3 + 0.01 << ",\n";
  }
  const auto a = json_of("compare " + preset + " --data " + data);
  ASSERT_EQ(a["rows"].size(), 4u);
  for (const auto& row : a["rows"]) {
    // the reference is solved again here: the same input gives the same double
    EXPECT_EQ(row["e_reference"].get<double>(), e9);
    EXPECT_NEAR(row["error"].get<double>(), 2e4 * row["dt"].get<double>(), 1e-15);  // e's rounding
  }
  ASSERT_EQ(a["orders"].size(), 1u);
  EXPECT_NEAR(a["orders"][0]["order"].get<double>(), 1.0, 1e-9);  // exact power law up to rounding
  EXPECT_EQ(a["orders"][0]["label"], "first");
  EXPECT_NEAR(a["max_abs_error"].get<double>(), 2e4 * 4e-7, 1e-15);

  const std::string plots = (std::filesystem::temp_directory_path() / "pendular_compare_plot").string();
  std::filesystem::remove_all(plots);
  const auto b = json_of("compare " + preset + " --data " + by_st + " --plot " + plots);
  ASSERT_EQ(b["rows"].size(), 5u);
  EXPECT_NEAR(b["rows"][4]["error"].get<double>(), 0.01, 1e-15);
  ASSERT_EQ(b["orders"].size(), 1u);
  EXPECT_NEAR(b["orders"][0]["order"].get<double>(), 2.0, 1e-9);
  EXPECT_EQ(b["orders"][0]["points_fitted"], 3);  // the 1e-12 row is below what the reference resolves
  EXPECT_EQ(b["max_abs_error_line"], 6);
  EXPECT_TRUE(std::filesystem::exists(plots + "/compare.csv"));
  EXPECT_TRUE(std::filesystem::exists(plots + "/compare_error.gp"));

  // pendular's own table (St and v0 both): its own e, so every error is zero
  const std::string table = temp_path("pendular_compare_table.csv");
  ASSERT_EQ(run("table " + preset + " --St 2,5,9 --out " + table).status, 0);
  const auto own = json_of("compare " + preset + " --data " + table);
  ASSERT_EQ(own["rows"].size(), 3u);
  EXPECT_EQ(own["max_abs_error"].get<double>(), 0.0);

  const std::string bad = temp_path("pendular_compare_bad.csv");
  for (const auto& [text, needle] : std::vector<std::pair<std::string, std::string>>{
           {"St,v0,e\n3,0.1,0.2\n", "line 2: St = 3 is not the Stokes number of v0 = 0.1 m/s"},
           {"dt,e\n1e-8,0.2\n", "the header needs a column St or v0"},
           {"St,dt\n3,1e-8\n", "has no column e"},
           {"St,e,dt\n3,0.2,-1e-8\n", "line 2: dt = -1e-08 is out of range; allowed: 0 < dt <= 1 s"},
           {"St,e\n3,x\n", "line 2: e = \"x\" is not a finite number"},
           {"v0,e\n300,0.2\n", "line 2: v0 = 300"},
           {"St,e,dt\n3,0.2,1e-8\n3,0.3,1e-8\n", "two rows with the same dt"},
           {"St,e\n", "no data rows"},
       }) {
    std::ofstream(bad) << text;
    expect_refused({"compare " + preset + " --data " + bad, needle});
  }
}
