#include "superclothoid/study/template.h"

#include <cctype>
#include <stdexcept>

namespace sc::study {

TemplateValues& TemplateValues::set(const std::string& name, std::string value) {
  values_[name] = std::move(value);
  return *this;
}

TemplateValues& TemplateValues::setFlag(const std::string& name, bool on) {
  return set(name, on ? "1" : "");
}

TemplateValues& TemplateValues::setList(const std::string& name) {
  lists_[name];
  return *this;
}

TemplateValues& TemplateValues::addItem(const std::string& name) {
  return lists_[name].emplace_back();
}

const std::string* TemplateValues::value(const std::string& name) const {
  const auto it = values_.find(name);
  return it == values_.end() ? nullptr : &it->second;
}

const std::vector<TemplateValues>* TemplateValues::list(const std::string& name) const {
  const auto it = lists_.find(name);
  return it == lists_.end() ? nullptr : &it->second;
}

namespace {

struct Node {
  enum class Kind { Text, Value, Section, Inverted } kind = Kind::Text;
  std::string text;  // Text: the text; otherwise the name
  int line = 1;
  std::vector<Node> children;
};

class Parser {
 public:
  Parser(std::string_view text, std::string_view name) : text_(text), name_(name) {}

  std::vector<Node> parse() {
    std::vector<Node> root;
    std::vector<std::vector<Node>*> open{&root};
    std::vector<const Node*> sections;
    std::size_t pos = 0;
    while (pos < text_.size()) {
      const std::size_t tag = text_.find("{{", pos);
      if (tag == std::string_view::npos) {
        addText(*open.back(), pos, text_.size());
        break;
      }
      const std::size_t close = text_.find("}}", tag + 2);
      const int line = lineAt(tag);
      if (close == std::string_view::npos) fail(line, "'{{' without '}}'");
      const std::string_view inner = text_.substr(tag + 2, close - tag - 2);
      const char sigil = inner.empty() ? '\0' : inner.front();
      const bool block = sigil == '#' || sigil == '^' || sigil == '/' || sigil == '!';
      std::size_t textEnd = tag, next = close + 2;
      if (block) standalone(tag, close + 2, textEnd, next);
      addText(*open.back(), pos, textEnd);
      pos = next;
      if (sigil == '!') continue;
      const std::string name = checkedName(block ? inner.substr(1) : inner, line);
      if (sigil == '#' || sigil == '^') {
        Node node;
        node.kind = sigil == '#' ? Node::Kind::Section : Node::Kind::Inverted;
        node.text = name;
        node.line = line;
        open.back()->push_back(std::move(node));
        sections.push_back(&open.back()->back());
        open.push_back(&open.back()->back().children);
      } else if (sigil == '/') {
        if (sections.empty()) fail(line, "{{/" + name + "}} closes no section");
        if (sections.back()->text != name)
          fail(line, "{{/" + name + "}} closes {{#" + sections.back()->text + "}} of line " +
                         std::to_string(sections.back()->line));
        sections.pop_back();
        open.pop_back();
      } else {
        Node node;
        node.kind = Node::Kind::Value;
        node.text = name;
        node.line = line;
        open.back()->push_back(std::move(node));
      }
    }
    if (!sections.empty())
      fail(sections.back()->line, "{{#" + sections.back()->text + "}} is never closed");
    return root;
  }

  [[noreturn]] void fail(int line, const std::string& what) const {
    throw std::invalid_argument(std::string(name_) + ":" + std::to_string(line) + ": " + what);
  }

 private:
  static bool blank(std::string_view s) {
    return s.find_first_not_of(" \t\r") == std::string_view::npos;
  }

  // A block tag alone on its line takes the line with it: the text before it ends at the
  // line start and parsing resumes after the line's newline.
  void standalone(std::size_t tag, std::size_t after, std::size_t& textEnd,
                  std::size_t& next) const {
    const std::size_t before = text_.rfind('\n', tag);
    const std::size_t lineStart = before == std::string_view::npos ? 0 : before + 1;
    std::size_t lineEnd = text_.find('\n', after);
    if (lineEnd == std::string_view::npos) lineEnd = text_.size();
    if (!blank(text_.substr(lineStart, tag - lineStart)) ||
        !blank(text_.substr(after, lineEnd - after)))
      return;
    textEnd = lineStart;
    next = lineEnd == text_.size() ? lineEnd : lineEnd + 1;
  }

  void addText(std::vector<Node>& nodes, std::size_t from, std::size_t to) const {
    if (to <= from) return;
    Node node;
    node.text = std::string(text_.substr(from, to - from));
    nodes.push_back(std::move(node));
  }

  std::string checkedName(std::string_view raw, int line) const {
    const std::size_t b = raw.find_first_not_of(' ');
    const std::size_t e = raw.find_last_not_of(' ');
    const std::string_view name = b == std::string_view::npos ? "" : raw.substr(b, e - b + 1);
    if (name.empty()) fail(line, "empty tag");
    for (char c : name)
      if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.' || c == '-'))
        fail(line, "malformed tag {{" + std::string(raw) + "}}");
    return std::string(name);
  }

  int lineAt(std::size_t offset) const {
    int line = 1;
    for (std::size_t i = 0; i < offset && i < text_.size(); ++i)
      if (text_[i] == '\n') ++line;
    return line;
  }

  std::string_view text_, name_;
};

struct Lookup {
  const std::string* value = nullptr;
  const std::vector<TemplateValues>* list = nullptr;
};

Lookup lookup(const std::vector<const TemplateValues*>& scope, const std::string& name) {
  for (auto it = scope.rbegin(); it != scope.rend(); ++it) {
    if (const std::string* v = (*it)->value(name)) return {v, nullptr};
    if (const auto* l = (*it)->list(name)) return {nullptr, l};
  }
  return {};
}

void render(const std::vector<Node>& nodes, std::vector<const TemplateValues*>& scope,
            const Parser& parser, std::string& out) {
  for (const Node& node : nodes) {
    if (node.kind == Node::Kind::Text) {
      out += node.text;
      continue;
    }
    const Lookup found = lookup(scope, node.text);
    if (!found.value && !found.list) parser.fail(node.line, "unknown name {{" + node.text + "}}");
    switch (node.kind) {
      case Node::Kind::Value:
        if (!found.value) parser.fail(node.line, "{{" + node.text + "}} is a list, not a value");
        out += *found.value;
        break;
      case Node::Kind::Section:
        if (found.value) {
          if (!found.value->empty()) render(node.children, scope, parser, out);
        } else {
          for (const TemplateValues& item : *found.list) {
            scope.push_back(&item);
            render(node.children, scope, parser, out);
            scope.pop_back();
          }
        }
        break;
      case Node::Kind::Inverted:
        if (found.value ? found.value->empty() : found.list->empty())
          render(node.children, scope, parser, out);
        break;
      case Node::Kind::Text: break;
    }
  }
}

}  // namespace

std::string renderTemplate(std::string_view text, const TemplateValues& values,
                           std::string_view templateName) {
  Parser parser(text, templateName);
  const std::vector<Node> nodes = parser.parse();
  std::vector<const TemplateValues*> scope{&values};
  std::string out;
  render(nodes, scope, parser, out);
  return out;
}

}  // namespace sc::study
