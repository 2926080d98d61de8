// Point-dipole moment from field samples (seed ch.4 eq 3, sec. III). See dipole_calibration.h.
#include "dipole_calibration.h"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <map>
#include <sstream>
#include <stdexcept>

#include "rotamag/magnet/dipole_field.h"
#include "rotamag/magnet/moment_fit.h"

namespace rotamag {

namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

std::vector<std::string> splitCsv(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream is(line);
  while (std::getline(is, cell, ',')) out.push_back(trim(cell));
  if (!line.empty() && line.back() == ',') out.push_back("");  // a trailing empty cell
  return out;
}

[[noreturn]] void fail(const std::string& source, std::size_t line, const std::string& why) {
  throw std::invalid_argument(source + ":" + std::to_string(line) + ": " + why);
}

}  // namespace

DipoleSamples parseDipoleSamplesCsv(std::istream& in, const std::string& source) {
  static const std::vector<std::string> kVectorCols = {"x", "y", "z", "bx", "by", "bz"};
  static const std::vector<std::string> kLineCols = {"r", "b"};
  DipoleSamples s;
  std::vector<std::string> cols;   // the accepted column names, in the order of kVectorCols / kLineCols
  std::vector<std::size_t> where;  // where[i]: index in the row of cols[i]
  std::size_t header_line = 0;
  std::string raw;
  for (std::size_t line = 1; std::getline(in, raw); ++line) {
    const std::string t = trim(raw);
    if (t.empty() || t[0] == '#') continue;
    const std::vector<std::string> cells = splitCsv(t);
    if (header_line == 0) {
      header_line = line;
      std::map<std::string, std::size_t> index;
      for (std::size_t i = 0; i < cells.size(); ++i) {
        std::string name;
        for (char ch : cells[i]) name += static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
        if (!index.emplace(name, i).second) fail(source, line, "column '" + cells[i] + "' appears twice");
      }
      s.form = index.count("r") || index.count("b") ? DipoleSamples::Form::kLine : DipoleSamples::Form::kVector;
      cols = s.form == DipoleSamples::Form::kVector ? kVectorCols : kLineCols;
      for (const auto& [name, i] : index) {
        bool known = false;
        for (const std::string& c : cols) known = known || c == name;
        if (!known)
          fail(source, line, "unknown column '" + cells[i] + "' (header must name x,y,z,bx,by,bz or r,b)");
      }
      for (const std::string& c : cols) {
        if (!index.count(c)) fail(source, line, "missing column '" + c + "' (header must name x,y,z,bx,by,bz or r,b)");
        where.push_back(index[c]);
      }
      continue;
    }
    if (cells.size() != cols.size())
      fail(source, line, "expected " + std::to_string(cols.size()) + " values, got " + std::to_string(cells.size()));
    std::vector<double> v(cols.size());
    for (std::size_t i = 0; i < cols.size(); ++i) {
      const std::string& cell = cells[where[i]];
      char* end = nullptr;
      errno = 0;
      const double x = std::strtod(cell.c_str(), &end);
      if (cell.empty() || end != cell.c_str() + cell.size() || errno == ERANGE || !std::isfinite(x))
        fail(source, line, "column '" + cols[i] + "': '" + cell + "' is not a finite number");
      v[i] = x;
    }
    if (s.form == DipoleSamples::Form::kVector) {
      const Vec3 p(v[0], v[1], v[2]);
      if (!(p.norm() > 0.0)) fail(source, line, "position is the magnet centre (x = y = z = 0)");
      s.positions.push_back(p);
      s.fields.emplace_back(v[3], v[4], v[5]);
    } else {
      if (!(v[0] > 0.0)) fail(source, line, "column 'r' must be > 0");
      if (v[1] < 0.0) fail(source, line, "column 'b' is a magnitude, must be >= 0");
      s.distances.push_back(v[0]);
      s.magnitudes.push_back(v[1]);
    }
  }
  if (header_line == 0) throw std::invalid_argument(source + ": no header row (x,y,z,bx,by,bz or r,b)");
  if (s.size() < 2)
    throw std::invalid_argument(source + ": needs at least 2 samples, got " + std::to_string(s.size()));
  return s;
}

DipoleSamples loadDipoleSamplesCsv(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw std::invalid_argument(path + ": cannot open");
  return parseDipoleSamplesCsv(f, path);
}

DipoleCalibration calibrateDipole(const DipoleSamples& s, const DipoleCalibrationOptions& o) {
  DipoleCalibration c;
  c.samples = s.size();
  std::optional<Vec3> dir;
  if (o.direction) {
    const double n = o.direction->norm();
    if (!o.direction->allFinite() || !(n > 0.0)) throw std::invalid_argument("--direction: must be a non-zero x,y,z");
    dir = *o.direction / n;
  }
  magnet::MomentFit fit;
  if (s.form == DipoleSamples::Form::kVector) {
    if (dir) {
      fit = magnet::fitDipoleMomentMagnitude(s.positions.data(), s.fields.data(), s.size(), *dir);
      c.method = "|m| along the given direction (ch.4 eq 3, least squares)";
    } else {
      fit = magnet::fitDipoleMoment(s.positions.data(), s.fields.data(), s.size());
      c.method = "moment vector (ch.4 eq 3, linear least squares)";
    }
    if (!fit.ok) throw std::invalid_argument("dipole fit: singular normal equations");
    c.moment = fit.moment;  // a negative fit along --direction points the other way: |m| > 0 either way
    c.magnitude = fit.moment.norm();
    c.direction_known = c.magnitude > 0.0;
    if (c.direction_known) c.direction = fit.moment / c.magnitude;
    double ss = 0.0;
    for (std::size_t i = 0; i < s.size(); ++i)
      ss += (s.fields[i] - magnet::dipoleFieldB(c.moment, s.positions[i])).squaredNorm();
    c.residual_rms = std::sqrt(ss / static_cast<double>(s.size()));
  } else {
    const double k = o.line == DipoleLine::kAlongMoment ? 2.0 : 1.0;
    fit = magnet::fitMomentFromLineMagnitudes(s.distances.data(), s.magnitudes.data(), s.size(), k);
    c.method = o.line == DipoleLine::kAlongMoment ? "|m| from |B| along the moment (|B| = mu0 |m| / 2 pi r^3)"
                                                  : "|m| from |B| across the moment, e.g. on the spin axis "
                                                    "(|B| = mu0 |m| / 4 pi r^3)";
    if (!fit.ok) throw std::invalid_argument("dipole fit: singular normal equations");
    c.magnitude = fit.magnitude;
    c.direction_known = dir.has_value();
    if (dir) c.direction = *dir;
    c.moment = c.direction_known ? Vec3(c.magnitude * c.direction) : Vec3::Zero();
    double ss = 0.0;
    for (std::size_t i = 0; i < s.size(); ++i) {
      const double r = s.distances[i];
      ss += std::pow(s.magnitudes[i] - k * kMu0 * c.magnitude / (4.0 * kPi * r * r * r), 2);
    }
    c.residual_rms = std::sqrt(ss / static_cast<double>(s.size()));
  }
  c.r_squared = fit.r_squared;
  if (!(c.magnitude > 0.0) || !std::isfinite(c.magnitude))
    throw std::invalid_argument("dipole fit: no positive moment fits these samples (|m| = " +
                                std::to_string(c.magnitude) + ")");
  return c;
}

namespace {

std::string vec(const Vec3& v, int prec) {
  std::ostringstream os;
  os << std::setprecision(prec) << "[" << v.x() << ", " << v.y() << ", " << v.z() << "]";
  return os.str();
}

}  // namespace

std::string dipoleCalibrationReport(const DipoleCalibration& c) {
  std::ostringstream os;
  os << std::setprecision(6);
  os << "point-dipole fit: " << c.method << ", " << c.samples << " samples\n";
  if (c.direction_known) os << "moment      " << vec(c.moment, 6) << " A m^2\n";
  os << "|m|         " << c.magnitude << " A m^2\n";
  if (c.direction_known) os << "direction   " << vec(c.direction, 6) << "\n";
  else os << "direction   not measured by a scalar fit (give --direction to write one)\n";
  os << "R^2         " << c.r_squared << "\n";
  os << "residual    " << c.residual_rms << " T RMS\n";
  return os.str();
}

std::string dipoleCalibrationYaml(const DipoleCalibration& c, const std::string& source) {
  std::ostringstream os;
  os << std::setprecision(9);
  os << "# rotamag calibrate dipole: point-dipole fit (seed ch.4 eq 3, sec. III) of " << c.samples << " samples from "
     << source << "\n";
  os << "# " << c.method << "\n";
  os << "# R^2 = " << c.r_squared << ", residual RMS = " << c.residual_rms << " T\n";
  os << "# Keys of a plant field_sources entry {type: rotating_dipole, ...} (moment_direction: magnet frame, spin "
        "angle 0)\n";
  os << "moment: " << c.magnitude << "  # |m_a| [A m^2]\n";
  if (c.direction_known) os << "moment_direction: " << vec(c.direction, 9) << "\n";
  else os << "# moment_direction: not measured by the scalar (r, b) fit\n";
  return os.str();
}

void saveDipoleCalibration(const DipoleCalibration& c, const std::string& path, const std::string& source) {
  std::ofstream f(path);
  if (!f) throw std::invalid_argument(path + ": cannot write");
  f << dipoleCalibrationYaml(c, source);
  if (!f) throw std::invalid_argument(path + ": write failed");
}

}  // namespace rotamag
