#include "superclothoid/geometry/json_view.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <system_error>

namespace sc::geometry {
namespace {

std::string typeName(const nlohmann::json& j) {
  if (j.is_null()) return "null";
  if (j.is_boolean()) return j.get<bool>() ? "true" : "false";
  if (j.is_number()) return readableNumber(j.get<double>());
  if (j.is_string()) return "a string";
  if (j.is_array()) return "an array";
  return "an object";
}

// Line and column of a byte offset in text (1-based).
std::string lineColumn(const std::string& text, std::size_t offset) {
  std::size_t line = 1, column = 1;
  for (std::size_t i = 0; i < offset && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  return "line " + std::to_string(line) + ", column " + std::to_string(column);
}

}  // namespace

JsonView::Document JsonView::parseString(const std::string& text, std::string source) {
  Document doc;
  doc.source = std::move(source);
  try {
    doc.json = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    // e.byte is 1-based, the position after the offending character.
    const std::size_t offset = e.byte == 0 ? 0 : e.byte - 1;
    std::string what = e.what();
    const auto pos = what.find("syntax error");
    if (pos != std::string::npos) what = what.substr(pos);
    throw InputError(doc.source, lineColumn(text, offset), "invalid JSON: " + what);
  } catch (const nlohmann::json::exception& e) {
    // A number beyond double range ("1e656", found by the fuzzer): nlohmann reports it as
    // out_of_range with the token but no position; locate the token in the text.
    std::string what = e.what();
    const auto id = what.find("] ");
    if (id != std::string::npos) what = what.substr(id + 2);
    std::string where;
    const auto open = what.find('\''), close = what.rfind('\'');
    if (open != std::string::npos && close > open + 1) {
      const auto at = text.find(what.substr(open + 1, close - open - 1));
      if (at != std::string::npos) where = lineColumn(text, at);
    }
    throw InputError(doc.source, where, "invalid JSON: " + what);
  }
  return doc;
}

JsonView::Document JsonView::parseFile(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file.string(), "", "cannot open the file for reading");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) throw InputError(file.string(), "", "read error");
  return parseString(buffer.str(), file.string());
}

bool JsonView::has(const std::string& key) const {
  return value_->is_object() && value_->contains(key);
}

void JsonView::requireObject() const {
  if (!value_->is_object()) fail("expected an object, got " + describe());
}

// Levenshtein distance (insertions, deletions, substitutions), for key suggestions.
static std::size_t editDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

void JsonView::requireKeys(std::initializer_list<std::string_view> known) const {
  requireKeys(std::vector<std::string_view>(known));
}

void JsonView::requireKeys(const std::vector<std::string_view>& known) const {
  requireObject();
  for (const auto& item : value_->items()) {
    const std::string& key = item.key();
    if (key == kCommentKey || std::find(known.begin(), known.end(), key) != known.end()) continue;
    std::string best;
    std::size_t bestDistance = 0;
    for (std::string_view k : known) {
      const std::size_t d = editDistance(key, std::string(k));
      if (best.empty() || d < bestDistance) best = k, bestDistance = d;
    }
    // A suggestion only when it is plausibly a misspelling: at most a third of the key wrong.
    std::string hint;
    if (!best.empty() && bestDistance * 3 <= std::max<std::size_t>(key.size(), 3))
      hint = "; did you mean \"" + best + "\"?";
    std::string all;
    for (std::string_view k : known) all += (all.empty() ? "" : ", ") + std::string(k);
    throw InputError(source_, path_,
                     "unknown key \"" + key + "\"" + hint + " (known: " + all + ")");
  }
}

void JsonView::requireArray() const {
  if (!value_->is_array()) fail("expected an array, got " + describe());
}

JsonView JsonView::at(const std::string& key) const {
  requireObject();
  auto it = value_->find(key);
  if (it == value_->end()) fail("missing required field \"" + key + "\"");
  return JsonView(*it, source_, path_ + "." + key);
}

std::optional<JsonView> JsonView::find(const std::string& key) const {
  requireObject();
  auto it = value_->find(key);
  if (it == value_->end() || it->is_null()) return std::nullopt;
  return JsonView(*it, source_, path_ + "." + key);
}

JsonView JsonView::at(std::size_t index) const {
  requireArray();
  if (index >= value_->size())
    fail("index " + std::to_string(index) + " out of range (size " +
         std::to_string(value_->size()) + ")");
  return JsonView((*value_)[index], source_, path_ + "[" + std::to_string(index) + "]");
}

std::size_t JsonView::size() const {
  requireArray();
  return value_->size();
}

std::vector<JsonView> JsonView::elements() const {
  requireArray();
  std::vector<JsonView> out;
  out.reserve(value_->size());
  for (std::size_t i = 0; i < value_->size(); ++i)
    out.emplace_back((*value_)[i], source_, path_ + "[" + std::to_string(i) + "]");
  return out;
}

double JsonView::number() const {
  if (!value_->is_number()) fail("expected a number, got " + describe());
  const double v = value_->get<double>();
  if (!std::isfinite(v)) fail("expected a finite number");
  return v;
}

double JsonView::positiveNumber() const {
  const double v = number();
  if (!(v > 0.0)) fail("expected a number > 0, got " + describe());
  return v;
}

double JsonView::nonNegativeNumber() const {
  const double v = number();
  if (v < 0.0) fail("expected a number >= 0, got " + describe());
  return v;
}

double JsonView::numberIn(double lo, double hi, std::string_view unit) const {
  const double v = number();
  if (!(v >= lo && v <= hi))
    fail("expected a number in [" + readableNumber(lo) + ", " + readableNumber(hi) + "]" +
         (unit.empty() ? std::string() : std::string(" ").append(unit)) + ", got " + describe());
  return v;
}

long long JsonView::integer() const {
  const double v = number();
  if (std::floor(v) != v || std::abs(v) > 9.0e15) fail("expected an integer, got " + describe());
  return static_cast<long long>(v);
}

std::string JsonView::string() const {
  if (!value_->is_string()) fail("expected a string, got " + describe());
  return value_->get<std::string>();
}

bool JsonView::boolean() const {
  if (!value_->is_boolean()) fail("expected true or false, got " + describe());
  return value_->get<bool>();
}

Vec2 JsonView::vec2() const {
  if (!value_->is_array() || value_->size() != 2) fail("expected [x, y], got " + describe());
  return {at(std::size_t{0}).number(), at(std::size_t{1}).number()};
}

std::vector<double> JsonView::numbers() const {
  requireArray();
  std::vector<double> out;
  out.reserve(value_->size());
  for (std::size_t i = 0; i < value_->size(); ++i) out.push_back(at(i).number());
  return out;
}

std::vector<Vec2> JsonView::points() const {
  requireArray();
  std::vector<Vec2> out;
  out.reserve(value_->size());
  for (std::size_t i = 0; i < value_->size(); ++i) out.push_back(at(i).vec2());
  return out;
}

double JsonView::number(const std::string& key, double fallback) const {
  auto v = find(key);
  return v ? v->number() : fallback;
}

std::string JsonView::string(const std::string& key, const std::string& fallback) const {
  auto v = find(key);
  return v ? v->string() : fallback;
}

bool JsonView::boolean(const std::string& key, bool fallback) const {
  auto v = find(key);
  return v ? v->boolean() : fallback;
}

void JsonView::fail(const std::string& what) const { throw InputError(source_, path_, what); }

std::string JsonView::describe() const { return typeName(*value_); }

void writeFileAtomically(const std::filesystem::path& file, const std::string& text) {
  const std::filesystem::path tmp = file.string() + ".partial";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out)
      throw InputError(file.string(), "",
                       "cannot open for writing (does the folder exist, may it be written?)");
    out << text;
    out.flush();
    if (!out) {
      std::error_code ec;
      std::filesystem::remove(tmp, ec);
      throw std::runtime_error(file.string() + ": write failed");
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, file, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw std::runtime_error(file.string() + ": cannot move the written file into place");
  }
}

}  // namespace sc::geometry
