# OpenCV's image processing and codecs, from Debian's libopencv-imgproc-dev and
# libopencv-imgcodecs-dev (which ship no CMake package file of their own).
find_path(OPENCV_INCLUDE_DIR opencv2/imgproc.hpp PATH_SUFFIXES opencv4 REQUIRED)
find_library(OPENCV_CORE_LIBRARY opencv_core REQUIRED)
find_library(OPENCV_IMGPROC_LIBRARY opencv_imgproc REQUIRED)
find_library(OPENCV_IMGCODECS_LIBRARY opencv_imgcodecs REQUIRED)

add_library(pendular_validation
  measured_data.cpp
  tracking.cpp
  fitting.cpp
  film.cpp
  synthesize.cpp
  discrepancy_model.cpp
  model_fit.cpp
  gp_correction.cpp
  discrepancy.cpp
  discrepancy_report.cpp
  dem_convergence.cpp
  integrator_comparison.cpp
  liggghts_export.cpp
  fit_plot.cpp
  drainage.cpp
  validation_report.cpp
  main_job.cpp
)
add_library(pendular::validation ALIAS pendular_validation)
target_include_directories(pendular_validation SYSTEM PUBLIC ${OPENCV_INCLUDE_DIR})
target_link_libraries(pendular_validation
  PUBLIC pendular_sweep Eigen3::Eigen ${OPENCV_IMGCODECS_LIBRARY} ${OPENCV_IMGPROC_LIBRARY} ${OPENCV_CORE_LIBRARY}
  PRIVATE pendular_warnings)
