#include "rotamag/bench/magnet_figure.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "rotamag/bench/plot.h"

namespace rotamag::bench {

namespace {

using plot::Axes;
using plot::Series;

const cv::Scalar kDevice(170, 90, 20), kDeviceCmd(100, 40, 0);  // blue (BGR)
const cv::Scalar kMagnet(20, 130, 240);                         // orange
const cv::Scalar kStart(40, 160, 40), kEnd(30, 30, 200);
const cv::Scalar kInk(30, 30, 30);

std::string f(const char* fmt, double v) {
  char b[64];
  std::snprintf(b, sizeof(b), fmt, v);
  return b;
}

template <class S, class Get>
Series path(const std::vector<S>& v, double from, double to, Get get, const cv::Scalar& c, int thick, const std::string& label) {
  Series s;
  s.colour = c;
  s.thickness = thick;
  s.label = label;
  double last = -1e300;
  for (const auto& x : v) {
    if (x.t < from || x.t > to || x.t - last < 0.05) continue;
    last = x.t;
    const Vec3 p = get(x);
    s.x.push_back(p.x() * 1e3), s.y.push_back(p.y() * 1e3);
  }
  return s;
}

}  // namespace

cv::Mat renderMagnetFigure(const MagnetScenario& sc, const MagnetRecording& rec, const std::vector<MagnetRowMetrics>& rows,
                           const std::vector<Vec3>& device_starts) {
  const int cols = 3, pw = 560, ph = 500;
  const int n = std::max<int>(1, static_cast<int>(rows.size()));
  const int nrows = (n + cols - 1) / cols;
  cv::Mat img(60 + nrows * ph, cols * pw, CV_8UC3, cv::Scalar(255, 255, 255));
  cv::putText(img, sc.name + ": top views (x-y, mm): device (blue), magnet (orange), commanded device path (dashed); thick = the row's window",
              cv::Point(15, 35), cv::FONT_HERSHEY_SIMPLEX, 0.6, kInk, 1, cv::LINE_AA);
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const MagnetRowMetrics& m = rows[k];
    const cv::Rect area(static_cast<int>(k % cols) * pw, 60 + static_cast<int>(k / cols) * ph, pw, ph);
    // The row's segment (for the thin context lines).
    std::size_t seg = 0;
    for (std::size_t i = 0; i < sc.segments.size(); ++i)
      if (sc.segments[i].name == m.segment) seg = i;
    const MagnetSegment& s = sc.segments[seg];
    // The panel's summary line goes under the plot box, below the x label.
    Axes ax(img, cv::Rect(area.x, area.y, area.width, area.height - 22), m.name, "x [mm]", "y [mm]");
    if (!m.skipped.empty()) {
      ax.setLimits(-1, 1, -1, 1);
      ax.drawFrame();
      cv::putText(img, "skipped:", cv::Point(area.x + 80, area.y + ph / 2 - 20), cv::FONT_HERSHEY_SIMPLEX, 0.6, kEnd, 1, cv::LINE_AA);
      // The reason, wrapped.
      std::string rest = m.skipped;
      int line = 0;
      while (!rest.empty() && line < 6) {
        std::size_t cut = rest.size() <= 48 ? rest.size() : rest.rfind(' ', 48);
        if (cut == std::string::npos || cut == 0) cut = std::min<std::size_t>(48, rest.size());
        cv::putText(img, rest.substr(0, cut), cv::Point(area.x + 80, area.y + ph / 2 + 8 + 22 * line), cv::FONT_HERSHEY_SIMPLEX, 0.45,
                    kInk, 1, cv::LINE_AA);
        rest = rest.substr(std::min(rest.size(), cut + 1));
        ++line;
      }
      continue;
    }
    auto devPos = [](const DeviceTruthSample& x) { return x.position; };
    auto magPos = [](const MagnetStateSample& x) { return x.position; };
    std::vector<DeviceTruthSample> dev;
    for (const auto& x : rec.truth)
      if (x.device_id == s.device_id) dev.push_back(x);
    std::vector<Series> all;
    all.push_back(path(dev, s.start, s.end(), devPos, cv::Scalar(230, 200, 170), 1, ""));
    all.push_back(path(rec.magnet, s.start, s.end(), magPos, cv::Scalar(170, 210, 250), 1, ""));
    // The magnet wide and under, the device narrow on top: with the magnet straight above the device (relative
    // placement) both stay visible.
    all.push_back(path(rec.magnet, m.from, m.to, magPos, kMagnet, 6, "magnet (window)"));
    all.push_back(path(dev, m.from, m.to, devPos, kDevice, 2, "device (window)"));
    if (s.task.path.size() >= 2 && seg < device_starts.size()) {
      Series c;
      c.colour = kDeviceCmd;
      c.thickness = 1;
      c.dashed = true;
      c.label = "commanded device path";
      for (const auto& q : s.task.path) {
        const Vec3 p = device_starts[seg] + q;
        c.x.push_back(p.x() * 1e3), c.y.push_back(p.y() * 1e3);
      }
      all.push_back(c);
    }
    ax.autoLimits(all, true, 0.12);
    ax.drawFrame();
    for (const auto& series : all) ax.plot(series);
    for (const Series* e : {&all[3], &all[2]}) {
      if (e->x.empty()) continue;
      cv::circle(img, ax.toPixel(e->x.front(), e->y.front()), 5, kStart, cv::FILLED, cv::LINE_AA);
      cv::circle(img, ax.toPixel(e->x.back(), e->y.back()), 5, kEnd, cv::FILLED, cv::LINE_AA);
    }
    if (!all[2].x.empty()) {
      ax.text(all[2].x.front(), all[2].y.front(), "z " + f("%.0f", m.magnet_start.z() * 1e3) + " mm", kMagnet);
      ax.text(all[2].x.back(), all[2].y.back(), "z " + f("%.0f", m.magnet_end.z() * 1e3) + " mm", kMagnet);
    }
    ax.legend({all[3], all[2]});
    std::string line = f("%.2f mm/s", m.mean_speed * 1e3);
    if (m.axis_error_max_deg) line += ", axis err max " + f("%.3f deg", *m.axis_error_max_deg);
    if (m.perpendicular_max_deg) line += ", perp max " + f("%.2f deg", *m.perpendicular_max_deg);
    line += ", F toward " + f("%.3f mN", m.force_toward * 1e3);
    cv::putText(img, line, cv::Point(area.x + 70, area.y + ph - 6), cv::FONT_HERSHEY_SIMPLEX, 0.42,
                m.pass && !*m.pass ? kEnd : kInk, 1, cv::LINE_AA);
  }
  return img;
}

bool writeMagnetFigure(const std::string& path, const MagnetScenario& sc, const MagnetRecording& rec,
                       const std::vector<MagnetRowMetrics>& rows, const std::vector<Vec3>& device_starts) {
  const cv::Mat img = renderMagnetFigure(sc, rec, rows, device_starts);
  try {
    return cv::imwrite(path, img);
  } catch (const cv::Exception&) {
    return false;
  }
}

}  // namespace rotamag::bench
