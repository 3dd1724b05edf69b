// One description per Params struct. Each stage's Params lists its fields once, in a
// static `Fields(self, visitor)` member, with name, range and meaning; the config loader, the
// `config --dump` writer and construction-time validation all walk that list, so a new
// field is added in one place.
#pragma once

#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/errors.h"

namespace handar {

struct IntRange {
  int min = std::numeric_limits<int>::min();
  int max = std::numeric_limits<int>::max();
};
struct RealRange {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
};
using Choices = std::vector<std::string>;

namespace params_detail {

[[noreturn]] void FailRange(const std::string& key, const std::string& value,
                            const std::string& allowed);
std::string FormatReal(double value);

// Checks every field against its declared range.
class RangeChecker {
 public:
  explicit RangeChecker(std::string section) : section_(std::move(section)) {}
  void operator()(const char* name, const int& value, IntRange r, const char* /*doc*/) {
    if (value < r.min || value > r.max)
      FailRange(Key(name), std::to_string(value),
                "[" + std::to_string(r.min) + ", " + std::to_string(r.max) + "]");
  }
  void operator()(const char* name, const double& value, RealRange r, const char* /*doc*/) {
    if (!(value >= r.min && value <= r.max))  // also rejects NaN
      FailRange(Key(name), FormatReal(value),
                "[" + FormatReal(r.min) + ", " + FormatReal(r.max) + "]");
  }
  void operator()(const char* /*name*/, const bool& /*value*/, const char* /*doc*/) {}
  void operator()(const char* name, const std::string& value, const Choices& choices,
                  const char* /*doc*/) {
    for (const auto& c : choices)
      if (c == value) return;
    std::string allowed;
    for (const auto& c : choices) allowed += (allowed.empty() ? "" : "|") + c;
    FailRange(Key(name), "\"" + value + "\"", allowed);
  }

 private:
  std::string Key(const char* name) const { return section_ + "." + name; }
  std::string section_;
};

// Writes every field into a JSON object.
class JsonWriter {
 public:
  explicit JsonWriter(nlohmann::json* out) : out_(out) {}
  template <class T, class R>
  void operator()(const char* name, const T& value, const R& /*range*/, const char* /*doc*/) {
    (*out_)[name] = value;
  }
  void operator()(const char* name, const bool& value, const char* /*doc*/) {
    (*out_)[name] = value;
  }

 private:
  nlohmann::json* out_;
};

// Reads the fields present in a JSON object; a key it does not know is an error.
class JsonReader {
 public:
  JsonReader(const nlohmann::json& in, std::string section)
      : in_(in), section_(std::move(section)) {}
  void operator()(const char* name, int& value, IntRange, const char*) { Read(name, &value); }
  void operator()(const char* name, double& value, RealRange, const char*) { Read(name, &value); }
  void operator()(const char* name, bool& value, const char*) { Read(name, &value); }
  void operator()(const char* name, std::string& value, const Choices&, const char*) {
    Read(name, &value);
  }
  // Called after the visit: every key of the object must have been a field.
  void RejectUnknownKeys() const;

 private:
  template <class T>
  void Read(const char* name, T* value);
  const nlohmann::json& in_;
  std::string section_;
  std::vector<std::string> seen_;
};

}  // namespace params_detail

// Throws InputError naming "section.key" when a field is outside its range.
template <class P>
void ValidateParams(const P& params, const std::string& section) {
  params_detail::RangeChecker checker(section);
  P::Fields(params, checker);
  if constexpr (requires { params.CheckConsistency(section); }) params.CheckConsistency(section);
}

template <class P>
nlohmann::json ParamsToJson(const P& params) {
  nlohmann::json out = nlohmann::json::object();
  params_detail::JsonWriter writer(&out);
  P::Fields(params, writer);
  return out;
}

// Overrides the fields present in `in` (other fields keep their values), then validates.
template <class P>
void ParamsFromJson(const nlohmann::json& in, const std::string& section, P* params) {
  if (!in.is_object()) throw InputError("config: '" + section + "' must be an object");
  params_detail::JsonReader reader(in, section);
  P::Fields(*params, reader);
  reader.RejectUnknownKeys();
  ValidateParams(*params, section);
}

}  // namespace handar
