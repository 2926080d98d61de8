// Validated readers for calculator requests (see json_fields.h).
#include "json_fields.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace rotamag::json_fields {

using nlohmann::json;

namespace {

[[noreturn]] void bad(const char* field, const std::string& why) {
  throw std::invalid_argument(std::string("field '") + field + "' " + why);
}

const json& require(const json& in, const char* field) {
  const auto it = in.find(field);
  if (it == in.end()) throw std::invalid_argument(std::string("missing field '") + field + "'");
  return *it;
}

}  // namespace

void requireObject(const json& in, std::initializer_list<const char*> allowed) {
  if (!in.is_object()) throw std::invalid_argument("input must be a JSON object");
  for (const auto& [key, value] : in.items()) {
    bool known = false;
    for (const char* a : allowed) known = known || key == a;
    if (known) continue;
    std::string list;
    for (const char* a : allowed) list += std::string(list.empty() ? "" : ", ") + a;
    throw std::invalid_argument("unknown field '" + key + "' (accepted: " + list + ")");
  }
}

double number(const json& in, const char* field) {
  const json& v = require(in, field);
  if (!v.is_number()) bad(field, "must be a number");
  const double x = v.get<double>();
  if (!std::isfinite(x)) bad(field, "must be finite");
  return x;
}

double positive(const json& in, const char* field) {
  const double x = number(in, field);
  if (!(x > 0.0)) bad(field, "must be > 0");
  return x;
}

long positiveInteger(const json& in, const char* field, long max) {
  const json& v = require(in, field);
  // 3.0 is accepted as 3 (JSON writers differ), 2.5 is not.
  if (!v.is_number()) bad(field, "must be an integer");
  const double x = v.get<double>();
  if (!std::isfinite(x) || x != std::floor(x)) bad(field, "must be an integer");
  if (x < 1.0 || x > static_cast<double>(max)) bad(field, "must be in [1, " + std::to_string(max) + "]");
  return static_cast<long>(x);
}

Vec3 vector3(const json& in, const char* field) {
  const json& a = require(in, field);
  if (!a.is_array() || a.size() != 3) bad(field, "must be an array of 3 numbers");
  Vec3 v;
  for (int i = 0; i < 3; ++i) {
    const json& e = a[static_cast<std::size_t>(i)];
    if (!e.is_number()) bad(field, "must be an array of 3 numbers");
    v[i] = e.get<double>();
    if (!std::isfinite(v[i])) bad(field, "must be finite");
  }
  return v;
}

Vec3 nonZeroVector3(const json& in, const char* field) {
  const Vec3 v = vector3(in, field);
  if (!(v.norm() > 0.0)) bad(field, "must not be zero");
  return v;
}

Vec3 unitVector3(const json& in, const char* field) {
  const Vec3 v = nonZeroVector3(in, field);
  const Vec3 u = v / v.norm();
  // A subnormal input loses its direction in the division.
  if (!u.allFinite() || std::abs(u.norm() - 1.0) > 1e-12) bad(field, "is too small to give a direction");
  return u;
}

std::vector<double> numbers(const json& in, const char* field, std::size_t max_count) {
  const json& a = require(in, field);
  if (!a.is_array()) bad(field, "must be an array of numbers");
  if (a.size() > max_count) bad(field, "has more than " + std::to_string(max_count) + " elements");
  std::vector<double> out;
  out.reserve(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    const std::string element = std::string(field) + "[" + std::to_string(i) + "]";
    if (!a[i].is_number()) bad(element.c_str(), "must be a number");
    out.push_back(a[i].get<double>());
    if (!std::isfinite(out.back())) bad(element.c_str(), "must be finite");
  }
  return out;
}

json toJson(const Vec3& v) { return json::array({v.x(), v.y(), v.z()}); }

void requireFiniteResult(bool finite, const char* fields, const char* what) {
  if (!finite) throw std::invalid_argument(std::string(fields) + ": " + what + " (result not finite)");
}

}  // namespace rotamag::json_fields
