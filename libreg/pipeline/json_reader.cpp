#include "pipeline/json_reader.h"

#include <climits>
#include <cmath>
#include <cstdint>

#include "core/error.h"

namespace brainshift {

namespace {

// One open object or array while parsing: the keys seen so far (objects) or the element
// index (arrays), for duplicate detection and the key path in messages.
struct OpenContainer {
  bool object = true;
  std::set<std::string> keys;
  std::string key;  // the current key (objects)
  long index = -1;  // the current element (arrays)
};

std::string keyPath(const std::vector<OpenContainer>& open) {
  std::string p;
  for (const auto& c : open) {
    if (c.object) p += (p.empty() ? "" : ".") + c.key;
    else p += "[" + std::to_string(c.index) + "]";
  }
  return p;
}

}  // namespace

nlohmann::json parseJsonFile(const std::string& text, const std::string& source) {
  using Event = nlohmann::json::parse_event_t;
  std::vector<OpenContainer> open;
  auto nextElement = [&open] {
    if (!open.empty() && !open.back().object) ++open.back().index;
  };
  auto callback = [&](int, Event event, nlohmann::json& parsed) {
    switch (event) {
      case Event::object_start:
      case Event::array_start:
        nextElement();
        open.push_back({event == Event::object_start, {}, {}, -1});
        break;
      case Event::object_end:
      case Event::array_end:
        open.pop_back();
        break;
      case Event::key: {
        OpenContainer& o = open.back();
        o.key = parsed.get<std::string>();
        if (!o.keys.insert(o.key).second) throw InputError(source + ": " + keyPath(open) + ": key given twice");
        break;
      }
      case Event::value:
        nextElement();
        break;
    }
    return true;
  };
  try {
    return nlohmann::json::parse(text, callback);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(source + ": not valid JSON: " + e.what());
  } catch (const nlohmann::json::out_of_range& e) {  // a number beyond a double's range (1e400)
    nextElement();  // the number failed before its value event counted it
    throw InputError(source + ": " + (open.empty() ? std::string("top level") : keyPath(open)) + ": " + e.what());
  }
}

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

int JsonObject::toInt(const nlohmann::json& v, const std::string& key) const {
  const bool inRange = v.is_number_unsigned() ? v.get<std::uint64_t>() <= static_cast<std::uint64_t>(INT_MAX)
                                              : v.get<std::int64_t>() >= INT_MIN && v.get<std::int64_t>() <= INT_MAX;
  if (!inRange) fail(key, "integer " + v.dump() + " is out of range (at most " + std::to_string(INT_MAX) + " in magnitude)");
  return v.get<int>();
}

int JsonObject::integer(const std::string& key) {
  const auto& v = require(key);
  if (!v.is_number_integer()) fail(key, "expected an integer, got " + v.dump());
  return toInt(v, key);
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
  if (v.is_number_integer()) return {toInt(v, key)};
  if (!v.is_array()) fail(key, "expected an array of integers, got " + v.dump());
  std::vector<int> out;
  for (const auto& x : v) {
    if (!x.is_number_integer()) fail(key, "expected integers, got " + x.dump());
    out.push_back(toInt(x, key));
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
