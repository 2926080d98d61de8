// The exact perspective outline of convex devices (camera::ConvexOutline: the rolling sphere and a capsule) against
// independent computations: the analytic cone-plane ellipse of a ball, and the convex hull of thousands of
// projected surface points; and the rendered silhouette's centroid against the outline's.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include <opencv2/imgproc.hpp>

#include "rotamag/camera/camera_model.h"
#include "rotamag/camera/convex_outline.h"
#include "rotamag/camera/device_geometry.h"
#include "rotamag/camera/silhouette_renderer.h"
#include "rotamag/config/coil_config.h"
#include "rotamag/vision/blob_detector.h"

using namespace rotamag::camera;

namespace {

constexpr double kPi = 3.14159265358979323846;

// A camera like the magnet rig's (f = 454.5 px, 656 x 490) looking along +z from the origin.
CameraModel straightCamera(bool distorted) {
  CameraModel c = lookAtCamera("c", {0, 0, 0}, {0, 0, 1}, {0, 1, 0}, 454.5, 656, 490);
  if (distorted) c.distortion = cv::Vec<double, 5>(-0.12, 0.03, 2e-4, -1e-4, 0);
  return c;
}

// Points on the surface of a convex body (world frame), for the brute-force outline.
std::vector<cv::Point3d> surfaceSamples(const DeviceGeometry& g, const Eigen::Vector3d& p, const Eigen::Vector3d& axis,
                                        int n) {
  std::mt19937 gen(5);
  std::normal_distribution<double> nd(0, 1);
  std::uniform_real_distribution<double> u(0, 1);
  const Eigen::Vector3d a = axis.normalized();
  const Eigen::Vector3d e1 = a.unitOrthogonal(), e2 = a.cross(e1);
  std::vector<cv::Point3d> out;
  for (int k = 0; k < n; ++k) {
    Eigen::Vector3d q;
    if (g.shape == BodyShape::kSphere) {
      q = p + g.body_radius * Eigen::Vector3d(nd(gen), nd(gen), nd(gen)).normalized();
    } else if (g.ends == CapsuleEnds::kHemispherical && k % 2 == 0) {
      // Half the points on the two hemispherical caps, half on the cylinder.
      Eigen::Vector3d n = Eigen::Vector3d(nd(gen), nd(gen), nd(gen)).normalized();
      q = p + (n.dot(a) >= 0 ? 0.5 : -0.5) * g.body_length * a + g.body_radius * n;
    } else if (g.ends == CapsuleEnds::kHemispherical) {
      const double s = (u(gen) - 0.5) * g.body_length, phi = 2 * kPi * u(gen);
      q = p + s * a + g.body_radius * (std::cos(phi) * e1 + std::sin(phi) * e2);
    } else {
      const double s = (u(gen) < 0.5 ? -0.5 : 0.5) * g.body_length, phi = 2 * kPi * u(gen);
      q = p + s * a + g.body_radius * (std::cos(phi) * e1 + std::sin(phi) * e2);
    }
    out.emplace_back(q.x(), q.y(), q.z());
  }
  return out;
}

}  // namespace

TEST(ConvexOutline, SphereIsTheConePlaneEllipse) {
  // Without distortion a ball's outline is the section of its tangent cone (half-angle beta, sin beta = R/d)
  // by the image plane: along the radial direction from tan(theta - beta) to tan(theta + beta), centre halfway,
  // semi-minor axis from the cone condition at that centre. Its centre is off the image of the ball's centre.
  const CameraModel cam = straightCamera(false);
  const double r = 6.35e-3, f = cam.fx();
  ConvexOutline outline;
  for (double theta_deg : {0.0, 10.0, 20.0, 30.0}) {
    const double theta = theta_deg * kPi / 180, d = 0.17;
    const Eigen::Vector3d p(d * std::sin(theta), 0, d * std::cos(theta));
    ASSERT_TRUE(outline.compute(cam, sphereGeometry(r), p, Eigen::Vector3d::UnitX()));
    const double beta = std::asin(r / d);
    const double c = 0.5 * (std::tan(theta + beta) + std::tan(theta - beta));
    const double a = 0.5 * (std::tan(theta + beta) - std::tan(theta - beta));
    const double cb = (c * std::sin(theta) + std::cos(theta)) / std::cos(beta);
    const double b = std::sqrt(cb * cb - c * c - 1);
    const cv::Point2d centroid = outline.centroid();
    const cv::Point2d image_of_centre = cam.project(p);
    std::printf("theta %4.1f deg: outline centre %.4f px beyond the image of the ball's centre (analytic %.4f)\n",
                theta_deg, centroid.x - image_of_centre.x, f * (c - std::tan(theta)));
    EXPECT_NEAR(centroid.x, cam.K(0, 2) + f * c, 0.005);
    EXPECT_NEAR(centroid.y, cam.K(1, 2), 0.005);
    EXPECT_NEAR(outline.area(), kPi * a * b * f * f, 5e-5 * kPi * a * b * f * f);
    if (theta_deg >= 20) {
      EXPECT_GT(centroid.x - image_of_centre.x, 0.2);  // the perspective shift is real
    }
  }
}

TEST(ConvexOutline, SphereAndCapsulesMatchTheHullOfProjectedSurfacePoints) {
  const CameraModel cam = straightCamera(true);
  const std::vector<DeviceGeometry> bodies = {sphereGeometry(6.35e-3), capsuleGeometry(7e-3, 16e-3),
                                              capsuleGeometry(7e-3, 30e-3, CapsuleEnds::kFlat)};
  const std::vector<Eigen::Vector3d> axes = {{1, 0, 0}, {0.3, 0.5, 0.8}, {0, 0, 1}, {1, -1, 0.2}};
  ConvexOutline outline;
  for (const auto& g : bodies) {
    for (const auto& axis : axes) {
      const Eigen::Vector3d p(0.04, -0.03, 0.16);
      ASSERT_TRUE(outline.compute(cam, g, p, axis.normalized()));
      std::vector<cv::Point2d> px;
      cam.project(surfaceSamples(g, p, axis, 60000), px);
      std::vector<cv::Point2f> pf(px.begin(), px.end()), hull;
      cv::convexHull(pf, hull);
      const cv::Moments m = cv::moments(hull);
      const cv::Point2d hull_centroid(m.m10 / m.m00, m.m01 / m.m00);
      const cv::Point2d c = outline.centroid();
      SCOPED_TRACE(::testing::Message() << "shape " << static_cast<int>(g.shape) << " ends " << static_cast<int>(g.ends)
                                         << " axis " << axis.transpose());
      // Sampled points lie on the true outline or inside it: the hull's area falls short by the sampling gaps.
      EXPECT_NEAR(outline.area(), m.m00, 1e-3 * m.m00);
      EXPECT_NEAR(c.x, hull_centroid.x, 0.08);
      EXPECT_NEAR(c.y, hull_centroid.y, 0.08);
    }
  }
}

TEST(ConvexOutline, RenderedSilhouetteCentroidIsTheOutlineCentroid) {
  // What the renderer fills is the outline with exact area coverage: the darkness-weighted centroid of the frame
  // (noise and vignetting off, so the backlight is flat) is the outline's centroid; the blob detector's binary
  // centroid adds its pixel quantization. Both are off the projected centre by the perspective and distortion
  // shift the localization removes.
  const CameraModel cam = straightCamera(true);
  RenderSettings rs;
  rs.vignetting = 0;
  const DeviceGeometry g = sphereGeometry(6.35e-3);
  SilhouetteRenderer renderer(cam, rs, g);
  renderer.setNoise(false);
  rotamag::vision::BlobDetector detector(cam, rotamag::vision::SegmentationSettings{});
  ConvexOutline outline;
  cv::Mat frame;
  double worst = 0, worst_blob = 0, worst_shift = 0, worst_area = 0;
  for (double x : {-0.08, -0.03, 0.0, 0.05, 0.09})
    for (double y : {-0.06, 0.0, 0.05}) {
      DevicePlacement d;
      d.position = {x, y, 0.17};
      d.geometry = &g;
      renderer.render({d}, frame);
      ASSERT_TRUE(outline.compute(cam, g, d.position, Eigen::Vector3d::UnitX()));
      double sw = 0, su = 0, sv = 0;
      for (int v = 0; v < frame.rows; ++v)
        for (int u = 0; u < frame.cols; ++u) {
          const double w = rs.background_level - frame.at<uint8_t>(v, u);
          if (w <= 0.5) continue;  // the flat backlight (8-bit rounding)
          sw += w, su += w * u, sv += w * v;
        }
      const cv::Point2d weighted(su / sw, sv / sw);
      const double area = sw / (rs.background_level - rs.silhouette_level);
      const cv::Point2d e = weighted - outline.centroid();
      worst = std::max(worst, std::hypot(e.x, e.y));
      worst_area = std::max(worst_area, std::abs(area / outline.area() - 1));
      const auto& blobs = detector.detect(frame, {});
      ASSERT_EQ(blobs.size(), 1u);
      const cv::Point2d eb = blobs[0].centroid - outline.centroid();
      worst_blob = std::max(worst_blob, std::hypot(eb.x, eb.y));
      const cv::Point2d s = outline.centroid() - cam.project(d.position);
      worst_shift = std::max(worst_shift, std::hypot(s.x, s.y));
    }
  std::printf("rendered (darkness-weighted) vs outline centroid: worst %.4f px, area within %.2f %%; blob "
              "detector (binary) %.3f px; outline vs projected centre: up to %.3f px\n", worst, 100 * worst_area,
              worst_blob, worst_shift);
  // The fill takes in the sub-pixels its edges touch: the disc grows by ~1/16 px (area +0.7 %), symmetrically.
  EXPECT_LT(worst, 0.02);
  EXPECT_LT(worst_area, 0.01);
  EXPECT_LT(worst_blob, 0.15);
  EXPECT_GT(worst_shift, 0.15);
}

TEST(ConvexOutline, GeometryValidationAndDeviceFile) {
  EXPECT_THROW(sphereGeometry(0).validate(), rotamag::ConfigError);
  EXPECT_THROW(sphereGeometry(std::nan("")).validate(), rotamag::ConfigError);
  EXPECT_THROW(capsuleGeometry(5e-3, -1e-3).validate(), rotamag::ConfigError);
  EXPECT_NO_THROW(capsuleGeometry(5e-3, 0).validate());
  EXPECT_DOUBLE_EQ(capsuleGeometry(7e-3, 16e-3).boundingRadius(), 15e-3);
  EXPECT_DOUBLE_EQ(capsuleGeometry(3e-3, 8e-3, CapsuleEnds::kFlat).boundingRadius(), 5e-3);
  // The shipped rolling sphere: the one device-file reader's radius.
  const DeviceGeometry g = loadDeviceGeometry(rotamag::configPath("devices/rolling_sphere.yaml"));
  EXPECT_EQ(g.shape, BodyShape::kSphere);
  EXPECT_DOUBLE_EQ(g.body_radius, 6.35e-3);
  EXPECT_FALSE(g.axisObservable());
}
