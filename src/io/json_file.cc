#include "keysketch/io/json_file.h"

#include <cmath>
#include <fstream>
#include <sstream>

namespace keysketch::io {

Result<nlohmann::json> ReadJsonFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) return Error{path + ": cannot open the file"};
  const std::streamoff size = in.tellg();
  if (size < 0) return Error{path + ": cannot read the file"};
  if (size > kMaxJsonFileBytes) {
    return Error{path + ": the file is " + std::to_string(size) + " bytes; at most " +
                 std::to_string(kMaxJsonFileBytes) + " are read"};
  }
  in.seekg(0);
  std::string text(static_cast<size_t>(size), '\0');
  if (!in.read(text.data(), size)) return Error{path + ": cannot read the file"};
  return ParseJson(text, path);
}

Result<nlohmann::json> ParseJson(const std::string& text, const std::string& name) {
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    // e.byte is 1-based and points just past the offending character.
    size_t line = 1, column = 1;
    const size_t end = std::min<size_t>(e.byte > 0 ? e.byte - 1 : 0, text.size());
    for (size_t i = 0; i < end; ++i) {
      if (text[i] == '\n') {
        ++line;
        column = 1;
      } else {
        ++column;
      }
    }
    std::string what = e.what();
    const size_t colon = what.rfind(": ");
    if (colon != std::string::npos) what = what.substr(colon + 2);
    return Error{name + ":" + std::to_string(line) + ":" + std::to_string(column) + ": not valid JSON: " + what};
  }
}

bool JsonReader::Fail(const std::string& place, const std::string& reason) {
  if (error_.empty()) error_ = file_ + ": " + (place.empty() ? "/" : place) + ": " + reason;
  return false;
}

bool JsonReader::Object(const nlohmann::json& j, const std::string& place) {
  return j.is_object() || Fail(place, "expected an object");
}

bool JsonReader::Array(const nlohmann::json& j, const std::string& place) {
  return j.is_array() || Fail(place, "expected an array");
}

bool JsonReader::Number(const nlohmann::json& j, const std::string& place, double* out) {
  if (!j.is_number()) return Fail(place, "expected a number");
  *out = j.get<double>();
  return std::isfinite(*out) || Fail(place, "not a finite number");
}

bool JsonReader::Integer(const nlohmann::json& j, const std::string& place, long long* out) {
  if (!j.is_number_integer()) return Fail(place, "expected an integer");
  *out = j.get<long long>();
  return true;
}

bool JsonReader::String(const nlohmann::json& j, const std::string& place, std::string* out) {
  if (!j.is_string()) return Fail(place, "expected a string");
  *out = j.get<std::string>();
  return true;
}

bool JsonReader::Bool(const nlohmann::json& j, const std::string& place, bool* out) {
  if (!j.is_boolean()) return Fail(place, "expected true or false");
  *out = j.get<bool>();
  return true;
}

const nlohmann::json* JsonReader::Member(const nlohmann::json& j, const std::string& place, const std::string& key,
                                         bool required) {
  auto it = j.find(key);
  if (it == j.end()) {
    if (required) Fail(place + "/" + key, "missing");
    return nullptr;
  }
  return &*it;
}

bool JsonReader::OnlyKnown(const nlohmann::json& j, const std::string& place,
                           std::initializer_list<const char*> known) {
  for (auto it = j.begin(); it != j.end(); ++it) {
    bool ok = false;
    for (const char* k : known) ok = ok || it.key() == k;
    if (!ok) return Fail(place + "/" + it.key(), "unknown field");
  }
  return true;
}

}  // namespace keysketch::io
