// Film thickness from images: rendered silhouettes of a disk of known radius with a
// film ring, blurred and noisy; the thickness must come back within one pixel.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "pendular/errors.hpp"
#include "validation/film.hpp"

using namespace pendular;
using namespace pendular::validation;

namespace {

/// A backlit sphere: bright background, dark disk of radius (sphere + film) pixels with a
/// slightly lighter film ring, sub-pixel centre, a drip below, Gaussian blur and noise.
std::string render(const std::string& name, double outer_px, double film_px, double cx, double cy, unsigned seed,
                   int size = 600) {
  const int scale = 8;  // draw at 8x and shrink, for anti-aliased edges
  cv::Mat big(size * scale, size * scale, CV_8UC1, cv::Scalar(225));
  const cv::Point centre(static_cast<int>(cx * scale), static_cast<int>(cy * scale));
  cv::circle(big, centre, static_cast<int>(outer_px * scale), cv::Scalar(60), cv::FILLED, cv::LINE_8);
  cv::circle(big, centre, static_cast<int>((outer_px - film_px) * scale), cv::Scalar(25), cv::FILLED, cv::LINE_8);
  cv::ellipse(big, cv::Point(centre.x, centre.y + static_cast<int>(outer_px * scale)),
              cv::Size(static_cast<int>(0.1 * outer_px * scale), static_cast<int>(0.15 * outer_px * scale)), 0, 0, 360,
              cv::Scalar(60), cv::FILLED);
  cv::Mat image;
  cv::resize(big, image, cv::Size(size, size), 0, 0, cv::INTER_AREA);
  cv::GaussianBlur(image, image, cv::Size(0, 0), 1.2);
  cv::Mat noise(image.size(), CV_16SC1);
  cv::RNG rng(seed);
  rng.fill(noise, cv::RNG::NORMAL, 0, 6);
  cv::Mat noisy;
  image.convertTo(noisy, CV_16SC1);
  noisy += noise;
  noisy.convertTo(image, CV_8UC1);
  const auto path = (std::filesystem::temp_directory_path() / name).string();
  cv::imwrite(path, image);
  return path;
}

}  // namespace

TEST(Film, ThicknessWithinOnePixel) {
  const double pixel = 20e-6;  // 20 um per pixel
  struct Case {
    double outer_px, film_px, cx, cy;
  };
  const Case cases[] = {
      {200.0, 8.4, 300.3, 290.7}, {150.5, 12.0, 280.0, 310.2}, {230.2, 5.1, 305.6, 300.0}, {120.0, 20.3, 250.9, 260.4}};
  unsigned seed = 1;
  for (const Case& k : cases) {
    std::string name = "pendular_film_";  // appended, not +: GCC 12 warns falsely on the + form
    name.append(std::to_string(seed)).append(".png");
    const std::string path = render(name, k.outer_px, k.film_px, k.cx, k.cy, seed);
    ++seed;
    FilmSettings s;
    s.pixel_size = pixel;
    s.radius = (k.outer_px - k.film_px) * pixel;
    const FilmResult r = measure_film(path, s);
    EXPECT_NEAR(r.thickness, k.film_px * pixel, pixel) << path;  // within one pixel
    EXPECT_NEAR(r.centre_x, k.cx, 1.5);
    EXPECT_NEAR(r.centre_y, k.cy, 1.5);
    EXPECT_EQ(r.thickness_sigma, 0.5 * pixel);
  }
}

TEST(Film, MicrosphereOffsetOfEquation19) {
  EXPECT_DOUBLE_EQ(roughness_offset(32.5e-6), 32.5e-6 * 5.0 / 3.0);
  const double pixel = 10e-6;
  const std::string path = render("pendular_film_rough.png", 250.0, 30.0, 300.0, 300.0, 9);
  FilmSettings s;
  s.pixel_size = pixel;
  s.radius = 200.0 * pixel;
  s.microsphere_radius = 12.0 * pixel;  // R_T = R + R_m + 2 R_m / 3 = R + 20 pixels
  EXPECT_NEAR(measure_film(path, s).thickness, 30.0 * pixel, pixel);
}

TEST(Film, HoleAndSuspensionWireAreIgnored) {
  cv::Mat image(400, 400, CV_8UC1, cv::Scalar(225));
  cv::circle(image, cv::Point(200, 210), 120, cv::Scalar(35), cv::FILLED);
  cv::circle(image, cv::Point(190, 200), 6, cv::Scalar(240), cv::FILLED);      // a glint
  cv::line(image, cv::Point(200, 0), cv::Point(200, 100), cv::Scalar(35), 3);  // the wire
  const auto path = (std::filesystem::temp_directory_path() / "pendular_film_wire.png").string();
  cv::imwrite(path, image);
  FilmSettings s{10e-6, 110 * 10e-6, 0.0};
  EXPECT_NEAR(measure_film(path, s).thickness, 10 * 10e-6, 10e-6);  // 10 pixels of film
}

TEST(Film, NotASilhouetteIsBadInput) {
  const auto dir = std::filesystem::temp_directory_path();
  cv::Mat flat(300, 300, CV_8UC1, cv::Scalar(128));
  cv::imwrite((dir / "pendular_flat.png").string(), flat);
  cv::Mat noise(300, 300, CV_8UC1);
  cv::randu(noise, 0, 255);
  cv::imwrite((dir / "pendular_noise.png").string(), noise);
  cv::Mat edge(300, 300, CV_8UC1, cv::Scalar(220));
  cv::circle(edge, cv::Point(10, 150), 100, cv::Scalar(30), cv::FILLED);
  cv::imwrite((dir / "pendular_edge.png").string(), edge);
  cv::Mat ellipse(300, 300, CV_8UC1, cv::Scalar(220));
  cv::ellipse(ellipse, cv::Point(150, 150), cv::Size(110, 60), 0, 0, 360, cv::Scalar(30), cv::FILLED);
  cv::imwrite((dir / "pendular_ellipse.png").string(), ellipse);
  cv::Mat box(300, 300, CV_8UC1, cv::Scalar(220));
  cv::rectangle(box, cv::Point(60, 100), cv::Point(240, 200), cv::Scalar(30), cv::FILLED);
  cv::imwrite((dir / "pendular_box.png").string(), box);
  FilmSettings s{10e-6, 0.5e-3, 0.0};
  for (const char* name :
       {"pendular_flat.png", "pendular_noise.png", "pendular_edge.png", "pendular_ellipse.png", "pendular_box.png"}) {
    EXPECT_THROW(measure_film((dir / name).string(), s), InputError) << name;
  }
  EXPECT_THROW(measure_film("/no/such/image.png", s), InputError);
  std::ofstream((dir / "pendular_text.png").string()) << "not an image";
  EXPECT_THROW(measure_film((dir / "pendular_text.png").string(), s), InputError);
}
