#pragma once
/// Film thickness from a backlit silhouette (seed section III.C): Otsu's threshold, the maximum
/// of the Euclidean distance transform (the radius of the sphere plus its film, at the centre),
/// minus the known sphere radius and, for microsphere-coated spheres, the roughness offset of
/// Eq. 19: R_T = R + R_m + H, H = 2 R_m / 3 (the mean height of a hemispherical element).
/// OpenCV's imgproc and imgcodecs (Debian's libopencv-imgproc-dev, -imgcodecs-dev) do the image work.
#include <string>

namespace pendular::validation {

struct FilmSettings {
  double pixel_size = 0.0;          ///< [m per pixel]
  double radius = 0.0;              ///< sphere radius R [m]
  double microsphere_radius = 0.0;  ///< R_m [m]; 0 for a sphere without microspheres
};

struct FilmResult {
  double thickness = 0.0;                 ///< h0 [m]
  double thickness_sigma = 0.0;           ///< [m]: half a pixel, the quantisation of the maximum
  double outer_radius = 0.0;              ///< sphere plus film [m]
  double centre_x = 0.0, centre_y = 0.0;  ///< [pixel]
  double otsu_threshold = 0.0;            ///< grey level
};

/// Measures one image. Throws InputError if the file is not an image or not a silhouette (no
/// contrast, the dark region touches the border, or it is not round enough to hold its own
/// inscribed disk), or if the settings are out of range.
FilmResult measure_film(const std::string& image_path, const FilmSettings& settings);

/// R_m + 2 R_m / 3 (Eq. 19): what the microsphere layer adds to the radius.
double roughness_offset(double microsphere_radius);

}  // namespace pendular::validation
