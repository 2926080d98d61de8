// 6-DOF resistance of a helical swimmer with a spherical head (seed ch.2 sec.2, eqs 2-38).
#include "rotamag/swimmer/resistance.h"

#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

namespace rotamag {

namespace {

void requireFinite(double x, const char* what) {
  if (!std::isfinite(x)) throw std::invalid_argument(std::string(what) + " must be finite");
}

void validateHelix(const HelixGeometry& helix, const DragCoefficients& xi) {
  requireFinite(helix.turns, "helix turns");
  requireFinite(helix.helix_radius, "helix radius");
  requireFinite(helix.pitch_angle, "helix pitch angle");
  requireFinite(xi.xi_parallel, "xi_parallel");
  requireFinite(xi.xi_perpendicular, "xi_perpendicular");
  if (helix.turns <= 0) throw std::invalid_argument("helix turns must be > 0");
  // The quadrature's panel count is an int (4 panels' worth per turn).
  if (helix.turns > 1e4) throw std::invalid_argument("helix turns must be <= 1e4");
  if (helix.helix_radius <= 0) throw std::invalid_argument("helix radius must be > 0");
  // theta = pi/2 is a flat ring (zero pitch); beyond it the parametrisation of eq 4 would flip handedness.
  if (!(helix.pitch_angle > 0 && helix.pitch_angle <= kPi / 2))
    throw std::invalid_argument("helix pitch angle must be in (0, pi/2]");
  if (xi.xi_parallel < 0 || xi.xi_perpendicular < 0)
    throw std::invalid_argument("drag coefficients xi_parallel, xi_perpendicular must be >= 0");
}

// 16-point Gauss-Legendre rule on [-1, 1], computed once by Newton iteration on P_16.
constexpr int kGaussOrder = 16;
struct GaussRule {
  std::array<double, kGaussOrder> node{};
  std::array<double, kGaussOrder> weight{};
};

GaussRule makeGaussRule() {
  GaussRule rule;
  const int n = kGaussOrder;
  for (int i = 0; i < n; ++i) {
    double x = std::cos(kPi * (i + 0.75) / (n + 0.5));  // Tricomi initial guess
    double dp = 0;
    for (int iter = 0; iter < 100; ++iter) {
      double p0 = 1, p1 = x;
      for (int k = 2; k <= n; ++k) {
        const double p2 = ((2.0 * k - 1) * x * p1 - (k - 1.0) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      dp = n * (x * p1 - p0) / (x * x - 1);
      const double dx = p1 / dp;
      x -= dx;
      if (std::abs(dx) < 1e-16) break;
    }
    // recompute derivative at the converged node for the weight
    double p0 = 1, p1 = x;
    for (int k = 2; k <= n; ++k) {
      const double p2 = ((2.0 * k - 1) * x * p1 - (k - 1.0) * p0) / k;
      p0 = p1;
      p1 = p2;
    }
    dp = n * (x * p1 - p0) / (x * x - 1);
    rule.node[i] = x;
    rule.weight[i] = 2.0 / ((1 - x * x) * dp * dp);
  }
  return rule;
}

const GaussRule& gaussRule() {
  static const GaussRule rule = makeGaussRule();
  return rule;
}

}  // namespace

Mat6 ResistanceMatrices::full() const {
  Mat6 m;
  m << A, B, B.transpose(), C;  // eq 35
  return m;
}

Mat3 ResistanceMatrices::D() const { return A.inverse(); }  // eq 40

Mat3 ResistanceMatrices::E() const { return -(A.inverse() * B); }  // eq 40

ResistanceMatrices ResistanceMatrices::operator+(const ResistanceMatrices& o) const {
  ResistanceMatrices r;
  r.A = A + o.A;
  r.B = B + o.B;
  r.C = C + o.C;
  return r;
}

ResistanceMatrices ResistanceMatrices::scaled(double s) const {
  ResistanceMatrices r;
  r.A = s * A;
  r.B = s * B;
  r.C = s * C;
  return r;
}

HelixResistanceIntegrals helixResistanceIntegrals(const HelixGeometry& helix, const DragCoefficients& xi,
                                                  int panels_per_quarter_turn) {
  validateHelix(helix, xi);
  if (panels_per_quarter_turn < 1) throw std::invalid_argument("panels_per_quarter_turn must be >= 1");
  const double r = helix.helix_radius;
  const double theta = helix.pitch_angle;
  const double st = std::sin(theta), ct = std::cos(theta);
  const double cot_theta = ct / st;  // 1/tan(theta) of eq 4 (0 for a flat ring)
  const double half_span = kPi * helix.turns;  // phi in [-pi n, pi n] (eqs 15-16)

  // Segment drag in its own frame, eq 6.
  const Mat3 xi_s = Vec3(xi.xi_parallel, xi.xi_perpendicular, xi.xi_perpendicular).asDiagonal();
  const Mat3 ry = Eigen::AngleAxisd(-theta, Vec3::UnitY()).toRotationMatrix();  // R_y(-theta)

  const int panels = panels_per_quarter_turn * static_cast<int>(std::ceil(4.0 * helix.turns - 1e-9));
  const double panel_width = 2.0 * half_span / panels;
  const GaussRule& g = gaussRule();

  HelixResistanceIntegrals out;
  out.lower_left.setZero();
  for (int p = 0; p < panels; ++p) {
    const double centre = -half_span + (p + 0.5) * panel_width;
    for (int i = 0; i < kGaussOrder; ++i) {
      const double phi = centre + 0.5 * panel_width * g.node[i];
      const double w = 0.5 * panel_width * g.weight[i] * r / st;  // ds = r_h dphi / sin(theta)
      const Mat3 h_R_s = Eigen::AngleAxisd(phi, Vec3::UnitX()).toRotationMatrix() * ry;  // hR_s = Rx(phi)Ry(-theta)
      const Mat3 xi_h = h_R_s * xi_s * h_R_s.transpose();                               // eq 8
      const Vec3 pos(r * phi * cot_theta, r * std::cos(phi), r * std::sin(phi));        // eq 4
      const Mat3 sp = skew(pos);
      out.matrices.A += w * xi_h;                                    // eq 15, first integral
      out.matrices.B += w * xi_h * sp.transpose();                   // eq 15, second integral
      out.lower_left += w * sp * xi_h;                               // eq 16, first integral
      out.matrices.C += w * sp * xi_h * sp.transpose();              // eq 16, second integral
    }
  }
  return out;
}

ResistanceMatrices helixResistanceQuadrature(const HelixGeometry& helix, const DragCoefficients& xi) {
  return helixResistanceIntegrals(helix, xi, 1).matrices;
}

ResistanceMatrices helixResistanceClosedForm(const HelixGeometry& helix, const DragCoefficients& xi) {
  validateHelix(helix, xi);
  // Exact evaluation of eqs 15-16 for any n (docs/physics.md, "Closed forms"). With t the unit tangent and
  // m = p x t:  Xi = xi_perp I + (xi_par - xi_perp) t t^T,  B = int xi_perp S{p}^T + dxi t m^T,
  //             C = int xi_perp (|p|^2 I - p p^T) + dxi m m^T.
  const double r = helix.helix_radius;
  const double s = std::sin(helix.pitch_angle), c = std::cos(helix.pitch_angle);
  const double kap = c / s;  // cot(theta)
  const double xp = xi.xi_perpendicular;
  const double dxi = xi.xi_parallel - xi.xi_perpendicular;
  const double N = kPi * helix.turns;
  const double sN = std::sin(N), cN = std::cos(N), s2N = std::sin(2 * N), c2N = std::cos(2 * N);
  const double h = 0.5 * s2N;                                  // (int cos^2 - int sin^2)/2
  const double J = -0.5 * N * c2N + 0.25 * s2N;                // int phi sin cos
  const double Dk = N * N * s2N + N * c2N - 0.5 * s2N;         // int phi^2 cos 2phi
  const double Kc = N * N * N / 3 + 0.5 * Dk;                  // int phi^2 cos^2
  const double Ks = N * N * N / 3 - 0.5 * Dk;                  // int phi^2 sin^2
  const double Isin = 2 * (sN - N * cN);                       // int phi sin

  ResistanceMatrices m;
  m.A(0, 0) = 2 * N * r / s * (xp + dxi * c * c);
  m.A(1, 1) = r / s * (2 * N * xp + dxi * s * s * (N - h));
  m.A(2, 2) = r / s * (2 * N * xp + dxi * s * s * (N + h));
  m.A(0, 2) = m.A(2, 0) = 2 * r * dxi * c * sN;

  m.B(0, 0) = 2 * N * r * r * dxi * c;
  m.B(0, 2) = r * r / s * (-2 * xp * sN - dxi * c * c * (Isin + 2 * sN));
  m.B(1, 1) = -r * r * dxi * c * (N - h - J);
  m.B(2, 0) = 2 * r * r / s * sN * (xp + dxi * s * s);
  m.B(2, 2) = -r * r * dxi * c * (N + h + J);

  const double r3s = r * r * r / s;
  m.C(0, 0) = 2 * N * r3s * (xp + dxi * s * s);
  m.C(0, 2) = m.C(2, 0) = r3s * (-xp * kap * Isin - dxi * s * c * (Isin + 2 * sN));
  m.C(1, 1) = r3s * (xp * (2 * kap * kap * N * N * N / 3 + N - h) + dxi * c * c * (N - h - 2 * J + Kc));
  m.C(2, 2) = r3s * (xp * (2 * kap * kap * N * N * N / 3 + N + h) + dxi * c * c * (N + h + 2 * J + Ks));
  return m;
}

ResistanceMatrices helixResistancePrinted(const HelixGeometry& helix, const DragCoefficients& xi) {
  validateHelix(helix, xi);
  // Eqs 18-30 transcribed as printed (including what docs/physics.md shows to be typos).
  const double n = helix.turns, r = helix.helix_radius, th = helix.pitch_angle;
  const double s = std::sin(th), c = std::cos(th), t = std::tan(th);
  const double xa = xi.xi_parallel, xp = xi.xi_perpendicular;
  const double pn = kPi * n;
  const double pnr3 = (pn * r) * (pn * r) * (pn * r);
  ResistanceMatrices m;
  const double a11 = 2 * pn * r * (xa * c * c + xp * s * s) / s;                       // eq 19
  const double a22 = pn * r * (xp + xa * c * c + xa * s * s) / s;                      // eq 20
  const double b11 = 2 * pn * r * r * (xa - xp) * c;                                   // eq 21
  const double b13 = -2 * pn * r * r * (xa - xp) * c / t;                              // eq 22
  const double b22 = -3 * pn * r * r * (xa - xp) * c / 2;                              // eq 23
  const double b33 = -pn * r * r * (xa - xp) * c / 2;                                  // eq 24
  const double c11 = 2 * pn * r * r * r * (xp * c * c + xa * s * s) / s;               // eq 25
  const double c13 = -2 * pn * r * r * r * (xp * c * c + xa * s * s) / (s * t);        // eq 26
  const double c22 = 2 * pn * r * r * r * (xa * c * c + xp * s * s - xp / 2) / s       // eq 27
                     + pn * r * r * r * (xa * c * c - xp * s * s - xp) / (2 * t * t * s)
                     + pnr3 * (xa * c * c - xp * s * s + xp) / (3 * t * t * s);       // eq 28
  const double c33 = pn * r * r * r * xp / s                                           // eq 29
                     - pn * r * r * r * (xp * c * c + xa * s * s - xp) / (2 * t * t * s)
                     + pnr3 * (xp * c * c + xa * s * s + xp) / (3 * t * t * s);       // eq 30
  m.A.diagonal() << a11, a22, a22;                                                     // eq 18
  m.B << b11, 0, b13, 0, b22, 0, 0, 0, b33;
  m.C << c11, 0, c13, 0, c22, 0, c13, 0, c33;
  return m;
}

ResistanceMatrices headResistance(const HeadGeometry& head) {
  requireFinite(head.radius, "head radius");
  requireFinite(head.offset, "head offset");
  requireFinite(head.viscosity, "viscosity");
  if (head.radius < 0) throw std::invalid_argument("head radius must be >= 0");
  if (head.viscosity < 0) throw std::invalid_argument("viscosity must be >= 0");
  ResistanceMatrices m;
  if (head.radius == 0) return m;
  const double xi_vm = 6 * kPi * head.viscosity * head.radius;                                      // Stokes, [17]
  const double xi_wm = 8 * kPi * head.viscosity * head.radius * head.radius * head.radius;
  // k along x_h, signed (eq 37 prints |k|, but S{k} of eq 34 carries the sign of the offset).
  const Mat3 sk = skew(Vec3(head.offset, 0, 0));
  m.A = xi_vm * Mat3::Identity();                                                                   // eq 34
  m.B = xi_vm * sk.transpose();
  m.C = xi_vm * sk * sk.transpose() + xi_wm * Mat3::Identity();
  return m;
}

ResistanceMatrices swimmerResistance(const HelixGeometry& helix, const DragCoefficients& xi,
                                     const HeadGeometry& head) {
  return helixResistanceQuadrature(helix, xi) + headResistance(head);  // eqs 35-38
}

DragCoefficients lighthillDrag(double viscosity, double filament_radius, double pitch, double pitch_angle) {
  requireFinite(viscosity, "viscosity");
  requireFinite(filament_radius, "filament radius");
  requireFinite(pitch, "pitch");
  requireFinite(pitch_angle, "pitch angle");
  if (viscosity < 0) throw std::invalid_argument("viscosity must be >= 0");
  if (filament_radius <= 0) throw std::invalid_argument("filament radius must be > 0");
  if (pitch <= 0) throw std::invalid_argument("pitch must be > 0");
  if (!(pitch_angle >= 0 && pitch_angle < kPi / 2)) throw std::invalid_argument("pitch angle must be in [0, pi/2)");
  // Lighthill (1976), SIAM Rev. 18:161: K_N = 4 pi mu / (ln(2q/a) + 1/2), K_S = 2 pi mu / ln(2q/a),
  // q = 0.09 Lambda, Lambda the wavelength measured ALONG the filament = pitch / cos(theta).
  const double arc_wavelength = pitch / std::cos(pitch_angle);
  const double lg = std::log(0.18 * arc_wavelength / filament_radius);
  if (!(lg > 0)) throw std::invalid_argument("filament too thick for slender-body drag: need 0.18 Lambda > a");
  DragCoefficients d;
  d.xi_perpendicular = 4 * kPi * viscosity / (lg + 0.5);
  d.xi_parallel = 2 * kPi * viscosity / lg;
  return d;
}

double pitchAngleFromPitch(double helix_radius, double pitch) {
  requireFinite(helix_radius, "helix radius");
  requireFinite(pitch, "pitch");
  if (helix_radius <= 0 || pitch <= 0) throw std::invalid_argument("helix radius and pitch must be > 0");
  return std::atan2(2 * kPi * helix_radius, pitch);  // tan(theta) = 2 pi r_h / pitch
}

}  // namespace rotamag
