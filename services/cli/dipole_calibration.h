#pragma once
// "rotamag calibrate dipole": the actuator magnet's point-dipole moment fitted to field samples (seed ch.4
// sec. III: |m_a| = 12.7 A m^2, R^2 = 0.999, from axial samples 30-140 mm), read from a CSV, written as the
// `moment` and `moment_direction` of a plant's field_sources rotating_dipole entry. No DDS.
//
// CSV: a header row naming the columns, then one sample a row; blank lines and lines starting with '#' are
// skipped; columns in any order, no others.
//   x,y,z,bx,by,bz   sample position relative to the magnet centre [m] (magnet frame at spin angle 0) and the
//                    measured flux density [T]: fits the full moment vector (ch.4 eq 3, linear least squares)
//   r,b              distance [m] along one line through the centre and the field magnitude |B| [T] there:
//                    fits |m| (the seed's axial protocol; the direction is not measured)
#include <cstddef>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "rotamag/util/types.h"

namespace rotamag {

struct DipoleSamples {
  enum class Form { kVector, kLine };
  Form form = Form::kVector;
  std::vector<Vec3> positions;     // kVector [m]
  std::vector<Vec3> fields;        // kVector [T]
  std::vector<double> distances;   // kLine [m]
  std::vector<double> magnitudes;  // kLine [T]
  std::size_t size() const { return form == Form::kVector ? positions.size() : distances.size(); }
};

// Parses the CSV; throws std::invalid_argument "source:line: why" for a bad header or row (wrong column
// count, not a finite number, a position at the magnet centre, r <= 0, |B| < 0) and for fewer than 2 samples.
DipoleSamples parseDipoleSamplesCsv(std::istream& in, const std::string& source);
DipoleSamples loadDipoleSamplesCsv(const std::string& path);

// Where the scalar (r, b) samples lie: on the spin axis / across the moment (|B| = mu0 |m| / (4 pi r^3), the
// seed's "axial position") or along the moment (twice that).
enum class DipoleLine { kAcrossMoment, kAlongMoment };

struct DipoleCalibrationOptions {
  // Vector samples: fit |m| along this known direction instead of the full vector. Scalar samples: the
  // direction written to the YAML (the fit cannot see it).
  std::optional<Vec3> direction;
  DipoleLine line = DipoleLine::kAcrossMoment;
};

struct DipoleCalibration {
  Vec3 moment = Vec3::Zero();     // [A m^2] (magnitude * direction when the direction is known)
  double magnitude = 0.0;         // |m| [A m^2], > 0
  bool direction_known = false;   // false: scalar fit without --direction
  Vec3 direction = Vec3::UnitZ(); // unit, valid when direction_known
  double r_squared = 0.0;         // 1 - SS_res / SS_tot
  double residual_rms = 0.0;      // sqrt(mean |B_i - B_model(p_i)|^2) [T] (vector residual; scalar for r,b)
  std::size_t samples = 0;
  std::string method;             // what was fitted, for the report
};

// Throws std::invalid_argument when the fit is singular or gives no positive moment.
DipoleCalibration calibrateDipole(const DipoleSamples& s, const DipoleCalibrationOptions& o = {});

// Human-readable summary: moment, |m|, R^2, residual RMS, samples.
std::string dipoleCalibrationReport(const DipoleCalibration& c);

// YAML with keys `moment` (and `moment_direction` when known), the fit quality as comments; it can be pasted
// into (or merged with) a plant file's field_sources entry {type: rotating_dipole, ...}.
std::string dipoleCalibrationYaml(const DipoleCalibration& c, const std::string& source);
void saveDipoleCalibration(const DipoleCalibration& c, const std::string& path, const std::string& source);

}  // namespace rotamag
