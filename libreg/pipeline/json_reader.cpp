#include "pipeline/json_reader.h"

#include <cmath>

#include "core/error.h"

namespace brainshift {

JsonObject::JsonObject(const nlohmann::json& value, std::string where)
    : json_(value), where_(std::move(where)) {
  if (!json_.is_object()) throw InputError(where_ + ": expected a JSON object");
}

void JsonObject::fail(const std::string& key, const std::string& message) const {
  throw InputError(path(key) + ": " + message);
}

bool JsonObject::has(const std::string& key) { return json_.contains(key); }

const nlohmann::json& JsonObject::require(const std::string& key) {
  if (!json_.contains(key)) fail(key, "required key is missing");
  read_.insert(key);
  return json_.at(key);
}

const nlohmann::json& JsonObject::value(const std::string& key) { return require(key); }

double JsonObject::number(const std::string& key) {
  const auto& v = require(key);
  if (!v.is_number()) fail(key, "expected a number, got " + v.dump());
  const double x = v.get<double>();
  if (!std::isfinite(x)) fail(key, "must be finite");
  return x;
}
double JsonObject::number(const std::string& key, double fallback) {
  return has(key) ? number(key) : fallback;
}

int JsonObject::integer(const std::string& key) {
  const auto& v = require(key);
  if (!v.is_number_integer()) fail(key, "expected an integer, got " + v.dump());
  return v.get<int>();
}
int JsonObject::integer(const std::string& key, int fallback) { return has(key) ? integer(key) : fallback; }

bool JsonObject::boolean(const std::string& key, bool fallback) {
  if (!has(key)) return fallback;
  const auto& v = require(key);
  if (!v.is_boolean()) fail(key, "expected true or false, got " + v.dump());
  return v.get<bool>();
}

std::string JsonObject::string(const std::string& key) {
  const auto& v = require(key);
  if (!v.is_string()) fail(key, "expected a string, got " + v.dump());
  return v.get<std::string>();
}
std::string JsonObject::string(const std::string& key, const std::string& fallback) {
  return has(key) ? string(key) : fallback;
}

std::vector<double> JsonObject::numbers(const std::string& key) {
  const auto& v = require(key);
  if (v.is_number()) return {number(key)};
  if (!v.is_array()) fail(key, "expected an array of numbers, got " + v.dump());
  std::vector<double> out;
  for (const auto& x : v) {
    if (!x.is_number() || !std::isfinite(x.get<double>())) fail(key, "expected finite numbers, got " + x.dump());
    out.push_back(x.get<double>());
  }
  return out;
}

std::vector<int> JsonObject::integers(const std::string& key) {
  const auto& v = require(key);
  if (v.is_number_integer()) return {v.get<int>()};
  if (!v.is_array()) fail(key, "expected an array of integers, got " + v.dump());
  std::vector<int> out;
  for (const auto& x : v) {
    if (!x.is_number_integer()) fail(key, "expected integers, got " + x.dump());
    out.push_back(x.get<int>());
  }
  return out;
}

Eigen::Vector3d JsonObject::vector3(const std::string& key) {
  const auto v = numbers(key);
  if (v.size() != 3) fail(key, "expected [x, y, z]");
  return {v[0], v[1], v[2]};
}

void JsonObject::done() const {
  for (const auto& [k, v] : json_.items())
    if (!read_.count(k)) throw InputError(path(k) + ": unknown key");
}

}  // namespace brainshift
