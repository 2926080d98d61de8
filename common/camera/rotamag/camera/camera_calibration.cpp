#include "rotamag/camera/camera_calibration.h"

#include <cmath>
#include <stdexcept>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "rotamag/camera/camera_rig.h"

namespace rotamag::camera {

CalibrationResult calibrateCamera(const std::vector<std::string>& image_paths, cv::Size board, double square,
                                  const std::string& camera_id) {
  if (board.width < 2 || board.height < 2) throw std::runtime_error("board needs at least 2x2 inner corners");
  if (!(square > 0)) throw std::runtime_error("square size must be positive");
  std::vector<cv::Point3f> object;
  for (int r = 0; r < board.height; ++r)
    for (int c = 0; c < board.width; ++c)
      object.emplace_back(static_cast<float>(c * square), static_cast<float>(r * square), 0.0f);

  CalibrationResult result;
  std::vector<std::vector<cv::Point3f>> object_points;
  std::vector<std::vector<cv::Point2f>> image_points;
  cv::Size size;
  for (const auto& path : image_paths) {
    const cv::Mat img = cv::imread(path, cv::IMREAD_GRAYSCALE);
    if (img.empty()) throw std::runtime_error(path + ": cannot read image");
    if (size.area() == 0) size = img.size();
    if (img.size() != size) throw std::runtime_error(path + ": image size differs from the first image");
    std::vector<cv::Point2f> corners;
    const bool found = cv::findChessboardCorners(
        img, board, corners, cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE | cv::CALIB_CB_FAST_CHECK);
    if (!found) {
      result.rejected.push_back(path);
      continue;
    }
    cv::cornerSubPix(img, corners, cv::Size(5, 5), cv::Size(-1, -1),
                     cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 50, 1e-4));
    image_points.push_back(corners);
    object_points.push_back(object);
  }
  if (image_points.size() < 3)
    throw std::runtime_error("only " + std::to_string(image_points.size()) + " of " +
                             std::to_string(image_paths.size()) + " images show the board; need at least 3");
  cv::Mat k, d;
  std::vector<cv::Mat> rvecs, tvecs;
  result.rms = cv::calibrateCamera(object_points, image_points, size, k, d, rvecs, tvecs);
  result.images_used = static_cast<int>(image_points.size());
  CameraModel& cam = result.camera;
  cam.camera_id = camera_id;
  cam.width = size.width;
  cam.height = size.height;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) cam.K(i, j) = k.at<double>(i, j);
  for (int i = 0; i < 5; ++i) cam.distortion[i] = static_cast<size_t>(i) < d.total() ? d.at<double>(i) : 0.0;
  cv::Mat r;
  cv::Rodrigues(rvecs[0], r);
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) cam.R(i, j) = r.at<double>(i, j);
    cam.t[i] = tvecs[0].at<double>(i);
  }
  return result;
}

double calibrateCameraFromImages(const std::vector<std::string>& image_paths, cv::Size board_inner_corners,
                                 double square_size, const std::string& out_yaml) {
  std::string id = "camera0";
  // The calibration file's name is the camera's ID (deploy/config/cameras/<id>.yaml) when it looks like one.
  const auto slash = out_yaml.find_last_of('/');
  std::string base = out_yaml.substr(slash == std::string::npos ? 0 : slash + 1);
  if (base.size() > 5 && base.substr(base.size() - 5) == ".yaml") base = base.substr(0, base.size() - 5);
  if (!base.empty() && base.size() <= 31) id = base;
  const CalibrationResult r = calibrateCamera(image_paths, board_inner_corners, square_size, id);
  saveCameraCalibration(out_yaml, r.camera, r.rms,
                        "checkerboard " + std::to_string(board_inner_corners.width) + "x" +
                            std::to_string(board_inner_corners.height) + ", " + std::to_string(r.images_used) +
                            " images; extrinsics = first board");
  return r.rms;
}

cv::Mat renderCheckerboard(const CameraModel& camera, const cv::Matx33d& board_R, const cv::Vec3d& board_t,
                           cv::Size inner, double square, double noise_sigma, unsigned seed) {
  constexpr int kSub = 4;
  const int w = camera.width, h = camera.height;
  std::vector<cv::Point2d> px;
  px.reserve(static_cast<size_t>(w) * h * kSub * kSub);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u)
      for (int sv = 0; sv < kSub; ++sv)
        for (int su = 0; su < kSub; ++su) px.emplace_back(u + (su + 0.5) / kSub - 0.5, v + (sv + 0.5) / kSub - 0.5);
  std::vector<cv::Point2d> n;
  camera.undistort(px, n);
  // Board plane in the camera frame: X = R [x y 0]^T + t; a ray s (nx, ny, 1) meets it where the board z is 0.
  const cv::Vec3d normal(board_R(0, 2), board_R(1, 2), board_R(2, 2));
  const double nd = normal.dot(board_t);
  cv::Mat img(h, w, CV_32F);
  const int squares_x = inner.width + 1, squares_y = inner.height + 1;
  size_t idx = 0;
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      double acc = 0;
      for (int s = 0; s < kSub * kSub; ++s, ++idx) {
        const cv::Vec3d ray(n[idx].x, n[idx].y, 1.0);
        const double denom = normal.dot(ray);
        double value = 40;  // background beyond the board
        if (std::abs(denom) > 1e-12) {
          const double sc = nd / denom;
          if (sc > 0) {
            const cv::Vec3d p = board_R.t() * (sc * ray - board_t);
            // Board coordinates: the first inner corner at (0,0); squares from -1 to inner.
            const double bx = p[0] / square + 1.0, by = p[1] / square + 1.0;
            if (bx >= -1 && by >= -1 && bx < squares_x + 1 && by < squares_y + 1) {
              value = 235;  // white margin
              if (bx >= 0 && by >= 0 && bx < squares_x && by < squares_y) {
                const int ix = static_cast<int>(std::floor(bx)), iy = static_cast<int>(std::floor(by));
                value = ((ix + iy) % 2 == 0) ? 25 : 235;
              }
            }
          }
        }
        acc += value;
      }
      img.at<float>(v, u) = static_cast<float>(acc / (kSub * kSub));
    }
  cv::GaussianBlur(img, img, cv::Size(0, 0), 0.6);
  if (noise_sigma > 0) {
    cv::Mat noise(h, w, CV_32F);
    cv::theRNG().state = seed;
    cv::randn(noise, 0.0, noise_sigma);
    img += noise;
  }
  cv::Mat out;
  img.convertTo(out, CV_8U);
  return out;
}

}  // namespace rotamag::camera
