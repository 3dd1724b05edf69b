#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/params.h"

namespace handar::params_detail {

void FailRange(const std::string& key, const std::string& value, const std::string& allowed) {
  throw InputError("config: " + key + " = " + value + " is out of range (allowed " + allowed + ")");
}

std::string FormatReal(double value) {
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  std::ostringstream s;
  s << value;
  return s.str();
}

namespace {
template <class T>
bool JsonHolds(const nlohmann::json& j) {
  if constexpr (std::is_same_v<T, bool>) return j.is_boolean();
  if constexpr (std::is_same_v<T, int>) return j.is_number_integer();
  if constexpr (std::is_same_v<T, double>) return j.is_number();
  if constexpr (std::is_same_v<T, std::string>) return j.is_string();
}
template <class T>
const char* TypeName() {
  if constexpr (std::is_same_v<T, bool>) return "a boolean";
  if constexpr (std::is_same_v<T, int>) return "an integer";
  if constexpr (std::is_same_v<T, double>) return "a number";
  if constexpr (std::is_same_v<T, std::string>) return "a string";
}
}  // namespace

template <class T>
void JsonReader::Read(const char* name, T* value) {
  seen_.emplace_back(name);
  auto it = in_.find(name);
  if (it == in_.end()) return;
  if (!JsonHolds<T>(*it))
    throw InputError("config: " + section_ + "." + name + " must be " + TypeName<T>());
  if constexpr (std::is_same_v<T, int>) {
    const auto wide = it->template get<long long>();
    if (wide < std::numeric_limits<int>::min() || wide > std::numeric_limits<int>::max())
      FailRange(section_ + "." + name, std::to_string(wide), "a 32-bit integer");
    *value = static_cast<int>(wide);
  } else {
    *value = it->template get<T>();
  }
}

template void JsonReader::Read<int>(const char*, int*);
template void JsonReader::Read<double>(const char*, double*);
template void JsonReader::Read<bool>(const char*, bool*);
template void JsonReader::Read<std::string>(const char*, std::string*);

void JsonReader::RejectUnknownKeys() const {
  for (const auto& item : in_.items())
    if (std::find(seen_.begin(), seen_.end(), item.key()) == seen_.end())
      throw InputError("config: unknown key '" + section_ + "." + item.key() + "'");
}

}  // namespace handar::params_detail
