#pragma once
// Read JSON documents with errors that name the file, the JSON path and what was expected.
//
//   JsonView root = JsonView::parseFile("scene.json");
//   double ei = root.at("rods").at(0).at("material").at("EI").positiveNumber();
//   // -> InputError "scene.json: $.rods[0].material.EI: expected a number > 0, got -1"

#include <cstddef>
#include <filesystem>
#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "superclothoid/geometry/input_error.h"
#include "superclothoid/geometry/types.h"

namespace sc::geometry {

class JsonView {
 public:
  JsonView(const nlohmann::json& value, std::string source, std::string path = "$")
      : value_(&value), source_(std::move(source)), path_(std::move(path)) {}

  // Parse a file or string; syntax errors name line and column. The document is owned by
  // the returned holder (keep it alive while views into it exist).
  struct Document {
    nlohmann::json json;
    std::string source;
    JsonView root() const { return JsonView(json, source); }
  };
  static Document parseFile(const std::filesystem::path& file);
  static Document parseString(const std::string& text, std::string source = "<string>");

  const nlohmann::json& raw() const { return *value_; }
  const std::string& source() const { return source_; }
  const std::string& path() const { return path_; }

  bool isObject() const { return value_->is_object(); }
  bool isArray() const { return value_->is_array(); }
  bool isString() const { return value_->is_string(); }
  bool isNumber() const { return value_->is_number(); }
  bool has(const std::string& key) const;

  // Members and elements. `at` throws when missing; `find` returns std::nullopt.
  JsonView at(const std::string& key) const;
  std::optional<JsonView> find(const std::string& key) const;
  JsonView at(std::size_t index) const;
  std::size_t size() const;                // of an array (throws if not an array)
  std::vector<JsonView> elements() const;  // of an array (throws if not an array)
  void requireObject() const;
  void requireArray() const;
  // An object whose every key is one of `known` (or "comment": a note in a hand-written
  // file, allowed in every object); otherwise an InputError naming the unknown key and its
  // path, with the nearest known key suggested ("did you mean ...?").
  static constexpr const char* kCommentKey = "comment";
  void requireKeys(std::initializer_list<std::string_view> known) const;
  void requireKeys(const std::vector<std::string_view>& known) const;

  // Typed values; each throws InputError naming the path and what was expected.
  double number() const;          // finite
  double positiveNumber() const;  // finite, > 0
  double nonNegativeNumber() const;
  // A finite number in [lo, hi] (a documented limit, physics/limits.h); `unit` goes into
  // the message ("expected a number in [0, 1e9] N m^2, got 1e308").
  double numberIn(double lo, double hi, std::string_view unit = {}) const;
  long long integer() const;
  std::string string() const;
  bool boolean() const;
  Vec2 vec2() const;  // [x, y]
  std::vector<double> numbers() const;
  std::vector<Vec2> points() const;  // [[x, y], ...]

  // Optional members with a default.
  double number(const std::string& key, double fallback) const;
  std::string string(const std::string& key, const std::string& fallback) const;
  bool boolean(const std::string& key, bool fallback) const;

  [[noreturn]] void fail(const std::string& what) const;

 private:
  std::string describe() const;
  const nlohmann::json* value_;
  std::string source_;
  std::string path_;
};

// Write text to `file` through a temporary file in the same folder and a rename, so a
// failure never leaves a partial file behind. A file that cannot be opened for writing (no
// such folder, no permission) is bad input: InputError naming it (exit 2); a write that
// fails midway (a full disk) throws std::runtime_error naming the file.
void writeFileAtomically(const std::filesystem::path& file, const std::string& text);

}  // namespace sc::geometry
