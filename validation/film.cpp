#include "validation/film.hpp"

#include <cmath>
#include <filesystem>
#include <vector>

#include <fmt/format.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "pendular/errors.hpp"
#include "src/io/csv.hpp"

namespace pendular::validation {

double roughness_offset(double microsphere_radius) { return microsphere_radius + 2.0 * microsphere_radius / 3.0; }

FilmResult measure_film(const std::string& image_path, const FilmSettings& s) {
  auto require = [](bool ok, const std::string& what) {
    if (!ok) throw InputError(what);
  };
  require(std::isfinite(s.pixel_size) && s.pixel_size > 0.0,
          fmt::format("--pixel-size = {} is out of range; allowed: > 0 m", s.pixel_size));
  require(std::isfinite(s.radius) && s.radius > 0.0,
          fmt::format("--radius = {} is out of range; allowed: > 0 m", s.radius));
  require(std::isfinite(s.microsphere_radius) && s.microsphere_radius >= 0.0,
          fmt::format("--microsphere-radius = {} is out of range; allowed: >= 0 m", s.microsphere_radius));
  require(std::filesystem::is_regular_file(image_path), fmt::format("film: {} is not a file", image_path));
  cv::Mat image;
  try {
    image = cv::imread(image_path, cv::IMREAD_GRAYSCALE);
  } catch (const cv::Exception& e) {  // e.g. a header claiming more pixels than OpenCV will allocate
    throw InputError(fmt::format(
        "film: {} cannot be decoded (OpenCV: {}): a broken image, or a header that claims more than the 2^30 "
        "pixels OpenCV will read",
        image_path, io::excerpt(e.err, 200)));
  }
  require(!image.empty(), fmt::format("film: {} is not an image OpenCV can read", image_path));

  // Otsu: the silhouette is dark on a bright backlight; it becomes the foreground (255)
  cv::Mat mask;
  const double threshold = cv::threshold(image, mask, 0, 255, cv::THRESH_BINARY_INV | cv::THRESH_OTSU);
  const double dark = cv::mean(image, mask)[0];
  cv::Mat background;
  cv::bitwise_not(mask, background);
  const double bright = cv::mean(image, background)[0];
  require(bright - dark >= 20.0,
          fmt::format("film: {} is not a silhouette: the two grey-level classes differ by {:.1f} "
                      "(need >= 20)",
                      image_path, bright - dark));
  // remove thin attachments (a suspension wire, a thread of oil) narrower than 7 pixels
  cv::morphologyEx(mask, mask, cv::MORPH_OPEN, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(7, 7)));
  // keep the largest dark component (the sphere with its film)
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8);
  int largest = 0, largest_area = 0;
  for (int i = 1; i < n; ++i) {
    if (stats.at<int>(i, cv::CC_STAT_AREA) > largest_area) {
      largest_area = stats.at<int>(i, cv::CC_STAT_AREA);
      largest = i;
    }
  }
  require(largest > 0, fmt::format("film: {} is not a silhouette: no dark region", image_path));
  const int left = stats.at<int>(largest, cv::CC_STAT_LEFT), top = stats.at<int>(largest, cv::CC_STAT_TOP);
  const int width = stats.at<int>(largest, cv::CC_STAT_WIDTH), height = stats.at<int>(largest, cv::CC_STAT_HEIGHT);
  require(left > 0 && top > 0 && left + width < image.cols && top + height < image.rows,
          fmt::format("film: {} is not a silhouette: the dark region touches the image border", image_path));
  // fill holes (a glint or a noise speckle inside the silhouette) from its outer contour
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(cv::Mat(labels == largest), contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  cv::Mat sphere = cv::Mat::zeros(image.size(), CV_8UC1);
  cv::drawContours(sphere, contours, -1, cv::Scalar(255), cv::FILLED);
  cv::Mat distance;
  cv::distanceTransform(sphere, distance, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  double max_distance = 0.0;
  cv::Point centre;
  cv::minMaxLoc(distance, nullptr, &max_distance, nullptr, &centre);
  // The maximum runs from the centre pixel to the nearest background pixel; on anti-aliased,
  // blurred renders of known disks it falls 0.42 pixels short of the edge on average (40 random
  // radii and sub-pixel centres), so half a pixel is added: residual bias +0.08 pixels.
  const double outer_px = max_distance + 0.5;
  require(outer_px >= 5.0, fmt::format("film: {} is not a silhouette of a sphere: the dark region holds no disk "
                                       "wider than {:.1f} pixels",
                                       image_path, outer_px));
  // round: its width is the inscribed disk's diameter (a drip below adds height, not width)
  require(std::abs(width - 2.0 * outer_px) <= std::max(4.0, 0.05 * outer_px),
          fmt::format("film: {} is not a silhouette of a sphere: the dark region is {} pixels wide, its inscribed "
                      "disk {:.1f}",
                      image_path, width, 2.0 * outer_px));
  FilmResult r;
  r.outer_radius = outer_px * s.pixel_size;
  r.thickness = r.outer_radius - s.radius - roughness_offset(s.microsphere_radius);
  require(r.thickness > -s.pixel_size,
          fmt::format("film: {}: the silhouette's radius {:.6g} m is smaller than --radius + the microsphere offset "
                      "({:.6g} m); check --radius, --microsphere-radius and --pixel-size",
                      image_path, r.outer_radius, s.radius + roughness_offset(s.microsphere_radius)));
  r.thickness_sigma = 0.5 * s.pixel_size;
  r.centre_x = centre.x;
  r.centre_y = centre.y;
  r.otsu_threshold = threshold;
  return r;
}

}  // namespace pendular::validation
