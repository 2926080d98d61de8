#pragma once
// Validated readers for the fields of a calculator's JSON request (the "rotamag solve ..." commands). Every
// failure throws std::invalid_argument naming the field, e.g. "field 'position' must not be zero".
#include <cstddef>
#include <initializer_list>
#include <vector>

#include <nlohmann/json.hpp>

#include "rotamag/util/types.h"

namespace rotamag::json_fields {

// The request must be a JSON object whose keys are all in `allowed` (a misspelt optional field must not
// silently keep its default); the message lists the accepted fields.
void requireObject(const nlohmann::json& in, std::initializer_list<const char*> allowed);

// A finite number.
double number(const nlohmann::json& in, const char* field);
// A finite number > 0.
double positive(const nlohmann::json& in, const char* field);
// An integer in [1, max].
long positiveInteger(const nlohmann::json& in, const char* field, long max);
// An array of 3 finite numbers.
Vec3 vector3(const nlohmann::json& in, const char* field);
// An array of 3 finite numbers, not all zero (e.g. a position relative to the magnet centre).
Vec3 nonZeroVector3(const nlohmann::json& in, const char* field);
// A direction: an array of 3 finite numbers, not all zero, returned normalised.
Vec3 unitVector3(const nlohmann::json& in, const char* field);
// An array of at most max_count finite numbers (may be empty).
std::vector<double> numbers(const nlohmann::json& in, const char* field, std::size_t max_count);

nlohmann::json toJson(const Vec3& v);

// Throws naming `fields` when a computed result is not finite (e.g. a position so close to the magnet centre
// that |p|^-4 overflows).
void requireFiniteResult(bool finite, const char* fields, const char* what);

}  // namespace rotamag::json_fields
