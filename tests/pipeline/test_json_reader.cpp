// parseJsonFile and JsonObject's integers: duplicate keys, numbers beyond a double and
// integers beyond an int are InputErrors naming the file and the key path.
#include <gtest/gtest.h>

#include "core/error.h"
#include "pipeline/json_reader.h"

using namespace brainshift;

namespace {

// The InputError message of `f`, or "accepted".
template <class F>
std::string refusal(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "accepted";
}

}  // namespace

TEST(JsonReader, ParsesValidJsonUnchanged) {
  const std::string text = R"({"a": 1, "b": {"c": [1, 2.5, {"d": "x"}], "e": true}, "f": [[1], [2]]})";
  EXPECT_EQ(parseJsonFile(text, "s.json"), nlohmann::json::parse(text));
}

TEST(JsonReader, DuplicateKeysAreRefusedNamingThePath) {
  EXPECT_EQ(refusal([] { parseJsonFile(R"({"threads": 1, "threads": 2})", "s.json"); }),
            "s.json: threads: key given twice");
  EXPECT_EQ(refusal([] { parseJsonFile(R"({"solver": {"type": "newton", "tol": 1, "type": "explicit"}})", "s.json"); }),
            "s.json: solver.type: key given twice");
  EXPECT_EQ(refusal([] {
              parseJsonFile(R"({"materials": [{"nu": 0.4}, {"E": [1, 2], "nu": 0.4, "nu": 0.3}]})", "s.json");
            }),
            "s.json: materials[1].nu: key given twice");
  // the same key in different objects is fine
  EXPECT_NO_THROW(parseJsonFile(R"({"a": {"x": 1}, "b": {"x": 2}, "c": [{"x": 1}, {"x": 2}]})", "s.json"));
}

TEST(JsonReader, NumbersBeyondADoubleAndInvalidJsonAreInputErrors) {
  std::string m = refusal([] { parseJsonFile(R"({"solver": {"duration_s": 1e400}})", "s.json"); });
  EXPECT_NE(m.find("s.json: solver.duration_s: "), std::string::npos) << m;
  EXPECT_NE(m.find("1e400"), std::string::npos) << m;
  m = refusal([] { parseJsonFile(R"({"a": [1, -1e999]})", "s.json"); });
  EXPECT_NE(m.find("s.json: a[1]: "), std::string::npos) << m;
  m = refusal([] { parseJsonFile(R"({"a": )", "s.json"); });
  EXPECT_NE(m.find("s.json: not valid JSON"), std::string::npos) << m;
}

TEST(JsonReader, IntegersOutsideTheIntRangeAreRefusedNamingTheKey) {
  const nlohmann::json j = nlohmann::json::parse(
      R"({"big": 4294967297, "small": -2147483649, "max": 2147483647, "min": -2147483648, "list": [1, 4294967297]})");
  JsonObject o(j, "s.json: model");
  EXPECT_EQ(o.integer("max"), 2147483647);
  EXPECT_EQ(o.integer("min"), -2147483647 - 1);
  std::string m = refusal([&] { o.integer("big"); });
  EXPECT_NE(m.find("s.json: model.big: integer 4294967297 is out of range"), std::string::npos) << m;
  m = refusal([&] { o.integer("small"); });
  EXPECT_NE(m.find("s.json: model.small: integer -2147483649 is out of range"), std::string::npos) << m;
  m = refusal([&] { o.integers("big"); });
  EXPECT_NE(m.find("s.json: model.big: integer 4294967297"), std::string::npos) << m;
  m = refusal([&] { o.integers("list"); });
  EXPECT_NE(m.find("s.json: model.list: integer 4294967297"), std::string::npos) << m;
}
