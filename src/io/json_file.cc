#include "json_file.h"

#include "keysketch/io/message_text.h"
#include "keysketch/io/read_file.h"

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <optional>
#include <set>
#include <sstream>
#include <utility>
#include <vector>

namespace keysketch::io {

Result<nlohmann::json> ReadJsonFile(const std::string& path) {
  Result<std::string> text = ReadJsonText(path);
  if (!text) return Error{text.error()};
  return ParseJson(*text, path);
}

Result<std::string> ReadJsonText(const std::string& path) { return ReadFileBounded(path, kMaxJsonFileBytes); }

namespace {

// Finds where parsing failed, for the message. nlohmann::json::parse reports syntax errors with a byte offset but
// a number too large for a double (1e999) only as out_of_range with no place; its SAX interface gives both.
class ErrorLocator : public nlohmann::json::json_sax_t {
 public:
  bool null() override { return true; }
  bool boolean(bool) override { return true; }
  bool number_integer(number_integer_t) override { return true; }
  bool number_unsigned(number_unsigned_t) override { return true; }
  bool number_float(number_float_t, const string_t&) override { return true; }
  bool string(string_t&) override { return true; }
  bool binary(binary_t&) override { return true; }
  bool start_object(std::size_t) override { return true; }
  bool key(string_t&) override { return true; }
  bool end_object() override { return true; }
  bool start_array(std::size_t) override { return true; }
  bool end_array() override { return true; }
  bool parse_error(std::size_t position, const std::string& token, const nlohmann::detail::exception& e) override {
    position_ = position;
    token_ = token;
    id_ = e.id;
    what_ = e.what();
    return false;
  }

  // The message after "[json.exception.parse_error.101] parse error at line 1, column 7: ".
  // What nlohmann quotes ("last read: '...'") is the file's text, of any length: quoted as every message quotes.
  std::string Reason() const {
    std::string reason = what_;
    const size_t tag = reason.find("] ");
    if (tag != std::string::npos) reason = reason.substr(tag + 2);
    if (reason.rfind("parse error", 0) == 0) {
      const size_t colon = reason.find(": ");
      if (colon != std::string::npos) reason = reason.substr(colon + 2);
    }
    const std::string last_read = "; last read: '";
    if (const size_t at = reason.find(last_read); at != std::string::npos && reason.back() == '\'') {
      const size_t from = at + last_read.size();
      return ForMessage(reason.substr(0, at), 4 * kMaxQuotedChars) +
             "; last read: " + QuoteForMessage(std::string_view(reason).substr(from, reason.size() - 1 - from));
    }
    return ForMessage(reason, 4 * kMaxQuotedChars);
  }
  // 0-based offset of the offending character: syntax errors point just past it, a number overflow just past the
  // number.
  size_t Offset() const {
    if (id_ == 406) return position_ >= token_.size() ? position_ - token_.size() : 0;
    return position_ > 0 ? position_ - 1 : 0;
  }
  bool number_overflow() const { return id_ == 406; }
  const std::string& token() const { return token_; }

 private:
  size_t position_ = 0;
  std::string token_;
  int id_ = 0;
  std::string what_;
};

// "name:line:column: " for the byte at `offset` (lines and columns from 1, columns in bytes).
std::string PlaceOf(const std::string& text, size_t offset, const std::string& name) {
  size_t line = 1, column = 1;
  const size_t end = std::min(offset, text.size());
  for (size_t i = 0; i < end; ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  return name + ":" + std::to_string(line) + ":" + std::to_string(column) + ": ";
}

// The offset of the opening quote of the `ordinal`-th key (from 0, in document order) of valid JSON text: a string
// followed by ':' is a key, and in valid JSON nothing else is.
size_t KeyOffset(const std::string& text, size_t ordinal) {
  size_t keys = 0;
  for (size_t i = 0; i < text.size(); ++i) {
    if (text[i] != '"') continue;
    const size_t open = i;
    for (++i; i < text.size() && text[i] != '"'; ++i) {
      if (text[i] == '\\') ++i;
    }
    size_t next = i + 1;
    while (next < text.size() && std::strchr(" \t\n\r", text[next]) && text[next] != '\0') ++next;
    if (next < text.size() && text[next] == ':' && keys++ == ordinal) return open;
  }
  return text.size();
}

}  // namespace

Result<nlohmann::json> ParseJson(const std::string& text, const std::string& name) {
  // nlohmann keeps the last of two equal keys in an object and says nothing; a second "joints" or two pins for one
  // bone are a mistake in the file, refused here for every reader. The callback sees each key as it is parsed.
  std::vector<std::set<std::string>> open_objects;
  size_t key_count = 0;
  std::optional<std::pair<size_t, std::string>> duplicate;  // the first: its ordinal among all keys, and the key
  auto find_duplicates = [&](int, nlohmann::json::parse_event_t event, nlohmann::json& parsed) {
    using Event = nlohmann::json::parse_event_t;
    if (event == Event::object_start) {
      open_objects.emplace_back();
    } else if (event == Event::object_end) {
      if (!open_objects.empty()) open_objects.pop_back();
    } else if (event == Event::key) {
      const std::string& key = parsed.get_ref<const std::string&>();
      if (!open_objects.empty() && !open_objects.back().insert(key).second && !duplicate) {
        duplicate.emplace(key_count, key);
      }
      ++key_count;
    }
    return true;
  };
  try {
    nlohmann::json j = nlohmann::json::parse(text, find_duplicates);
    if (!duplicate) return j;
  } catch (const nlohmann::json::exception&) {
    // parse_error for malformed text, out_of_range for a number that overflows a double; located below.
  }
  if (duplicate) {
    return Error{PlaceOf(text, KeyOffset(text, duplicate->first), name) + "key \"" + ForMessage(duplicate->second) +
                 "\" appears twice in one object; give it once"};
  }
  ErrorLocator locator;
  if (nlohmann::json::sax_parse(text, &locator)) return Error{name + ": not valid JSON"};
  const std::string place = PlaceOf(text, locator.Offset(), name);
  if (locator.number_overflow()) {
    return Error{place + "number " + ForMessage(locator.token()) + " is out of range (not a finite number)"};
  }
  return Error{place + "not valid JSON: " + locator.Reason()};
}

namespace {

// The first number in `j` that is not finite, as a JSON pointer below `place` and the value; false when none.
bool FindNonFinite(const nlohmann::json& j, const std::string& place, std::string* where, double* value) {
  if (j.is_number_float()) {
    *where = place;
    *value = j.get<double>();
    return !std::isfinite(*value);
  }
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it) {
      if (FindNonFinite(it.value(), place + "/" + it.key(), where, value)) return true;
    }
  } else if (j.is_array()) {
    for (size_t i = 0; i < j.size(); ++i) {
      if (FindNonFinite(j[i], place + "/" + std::to_string(i), where, value)) return true;
    }
  }
  return false;
}

}  // namespace

Status CheckFiniteNumbers(const nlohmann::json& j, const std::string& name) {
  std::string where;
  double value = 0;
  if (!FindNonFinite(j, "", &where, &value)) return Status::Ok();
  std::ostringstream message;
  message << name << ": " << ForMessage(where.empty() ? "/" : where, 4 * kMaxQuotedChars) << ": " << value
          << " is not a finite number; refused rather than written as null";
  return Error{message.str()};
}

bool JsonReader::Fail(const std::string& place, const std::string& reason) {
  if (!error_.empty()) return false;
  // Keys and strings from the file appear in the place and the reason: each key is shown as ForMessage shows it
  // (a control character in a JSON "\n" must not break the message's single line), the reason whole up to a few
  // quoted values' worth.
  std::string shown_place;
  for (size_t start = 1; start <= place.size();) {
    const size_t end = std::min(place.find('/', start), place.size());
    shown_place += "/" + ForMessage(std::string_view(place).substr(start, end - start));
    start = end + 1;
  }
  error_ = file_ + ": " + (shown_place.empty() ? "/" : shown_place) + ": " + ForMessage(reason, 4 * kMaxQuotedChars);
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

bool JsonReader::NumberWithin(const nlohmann::json& j, const std::string& place, double bound, const std::string& what,
                              double* out) {
  if (!Number(j, place, out)) return false;
  if (std::abs(*out) <= bound) return true;
  std::ostringstream message;
  message << std::setprecision(10) << *out << std::setprecision(6) << " is out of range: " << what << " is at most "
          << bound << " from 0";
  return Fail(place, message.str());
}

bool JsonReader::Integer(const nlohmann::json& j, const std::string& place, long long* out) {
  if (!j.is_number_integer()) return Fail(place, "expected an integer");
  if (j.is_number_unsigned() && j.get<unsigned long long>() > static_cast<unsigned long long>(LLONG_MAX)) {
    return Fail(place, "integer too large");
  }
  *out = j.get<long long>();
  return true;
}

bool JsonReader::Version(const nlohmann::json& j, const std::string& key, long long supported) {
  const nlohmann::json* version = Member(j, "", key, true);
  long long v = 0;
  if (!version || !Integer(*version, "/" + key, &v)) return false;
  if (v != supported) {
    return Fail("/" + key, "version " + std::to_string(v) + " is not supported (" + std::to_string(supported) + " is)");
  }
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
  // Another KeySketch file given for this one (a figure for a template): its kind, not its first field, is the
  // problem.
  const auto kind = [](std::string key) {
    key.erase(0, std::string("keysketch_").size());
    for (char& c : key) c = c == '_' ? ' ' : c;
    return key;
  };
  const auto is_kind_key = [](const std::string& key) { return key.rfind("keysketch_", 0) == 0; };
  for (const char* expected : known) {
    if (!place.empty() || !is_kind_key(expected) || j.contains(expected)) continue;
    for (auto it = j.begin(); it != j.end(); ++it) {
      if (!is_kind_key(it.key()) || !error_.empty()) continue;
      error_ =
          file_ + ": this is a KeySketch " + ForMessage(kind(it.key())) + " file, not a " + kind(expected) + " file";
      return false;
    }
  }
  for (auto it = j.begin(); it != j.end(); ++it) {
    bool ok = false;
    for (const char* k : known) ok = ok || it.key() == k;
    if (!ok) return Fail(place + "/" + it.key(), "unknown field");
  }
  return true;
}

}  // namespace keysketch::io
