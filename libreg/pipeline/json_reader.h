#pragma once
// Strict reading of JSON input files: every key must be known, every value of the right
// type, and every error names the file and the key path (e.g. "scene.json: materials[1].nu").
#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

namespace brainshift {

/// Parses `text` read from `source` (named in messages). Throws InputError naming the key
/// path on invalid JSON, a key given twice in one object (nlohmann would keep the last
/// silently), or a number beyond a double's range (e.g. 1e400).
nlohmann::json parseJsonFile(const std::string& text, const std::string& source);

/// A JSON object being read. Call the getters for every key you accept, then done(),
/// which rejects any key that was not asked for.
class JsonObject {
 public:
  /// `where`: "file: path.to.object" prefix for messages. Throws InputError if not an object.
  JsonObject(const nlohmann::json& value, std::string where);

  bool has(const std::string& key);
  double number(const std::string& key);
  double number(const std::string& key, double fallback);
  int integer(const std::string& key);
  int integer(const std::string& key, int fallback);
  bool boolean(const std::string& key, bool fallback);
  std::string string(const std::string& key);
  std::string string(const std::string& key, const std::string& fallback);
  Eigen::Vector3d vector3(const std::string& key);
  std::vector<double> numbers(const std::string& key);
  std::vector<int> integers(const std::string& key);
  /// A sub-object / sub-array, marked as read.
  const nlohmann::json& value(const std::string& key);
  /// "file: a.b.key" (the first level after the file name is separated by ": ").
  std::string path(const std::string& key) const {
    return where_ + (where_.find(": ") == std::string::npos ? ": " : ".") + key;
  }
  const std::string& where() const { return where_; }
  /// Throws InputError naming the first key never asked for.
  void done() const;
  [[noreturn]] void fail(const std::string& key, const std::string& message) const;

 private:
  int toInt(const nlohmann::json& v, const std::string& key) const;
  const nlohmann::json& require(const std::string& key);
  const nlohmann::json& json_;
  std::string where_;
  std::set<std::string> read_;
};

}  // namespace brainshift
