// Reading JSON files with messages that name the file and the place: "walk/01.json:3:14: syntax error ..."
// for malformed text, "walk/01.json: /joints/2/0: expected a number" for a wrong value.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "keysketch/core/limits.h"
#include "keysketch/core/result.h"

namespace keysketch::io {

// Reads and parses a JSON file; one larger than kMaxJsonFileBytes is refused before it is read.
Result<nlohmann::json> ReadJsonFile(const std::string& path);
// Reads a JSON file's text, with the same size limit and messages, for readers that parse it themselves.
Result<std::string> ReadJsonText(const std::string& path);
// Parses JSON text; `name` stands in for the file name in messages.
Result<nlohmann::json> ParseJson(const std::string& text, const std::string& name);

// Before JSON is written: every number in `j` must be finite, as nlohmann writes NaN and infinity as null (a file
// that no reader takes back). Fails with "<name>: /keyframes/3/joints/head/2: not a finite number (nan)".
Status CheckFiniteNumbers(const nlohmann::json& j, const std::string& name);

// Checked access to one JSON value; every failure becomes "<file>: <pointer>: <reason>".
class JsonReader {
 public:
  explicit JsonReader(std::string file) : file_(std::move(file)) {}
  const std::string& error() const { return error_; }
  bool failed() const { return !error_.empty(); }
  // Records a failure (the first one wins) and returns false.
  bool Fail(const std::string& place, const std::string& reason);

  // Each returns false (and records why) when `j` is not of the asked type.
  bool Object(const nlohmann::json& j, const std::string& place);
  bool Array(const nlohmann::json& j, const std::string& place);
  bool Number(const nlohmann::json& j, const std::string& place, double* out);  // finite numbers only
  // A finite number with |value| ≤ bound; `what` names the quantity and its unit for the message ("a drawn
  // coordinate, in pixels,").
  bool NumberWithin(const nlohmann::json& j, const std::string& place, double bound, const std::string& what,
                    double* out);
  bool Integer(const nlohmann::json& j, const std::string& place, long long* out);
  bool String(const nlohmann::json& j, const std::string& place, std::string* out);
  bool Bool(const nlohmann::json& j, const std::string& place, bool* out);
  // The member `key` of object `j` (at `place`), or nullptr; when required, its absence is a failure.
  const nlohmann::json* Member(const nlohmann::json& j, const std::string& place, const std::string& key,
                               bool required);
  // The format's version, the required member `key` of the top-level object `j`: true when it is `supported`.
  bool Version(const nlohmann::json& j, const std::string& key, long long supported);
  // Fails on members not in `known` (catches typos such as "lenght").
  bool OnlyKnown(const nlohmann::json& j, const std::string& place, std::initializer_list<const char*> known);

 private:
  std::string file_;
  std::string error_;
};

}  // namespace keysketch::io
