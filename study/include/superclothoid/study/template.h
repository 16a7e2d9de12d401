#pragma once
// A small text template for reports (logic-less, after Mustache):
//   {{name}}             the value of name
//   {{#name}}...{{/name}}  the text once per item of the list name, with the item's values
//                          in scope; once when name is a non-empty value (a flag)
//   {{^name}}...{{/name}}  the text when the list or value name is empty
//   {{! comment }}        nothing
// A section or comment tag alone on its line removes that line. Names are looked up in the
// innermost item first, then outwards. A name set nowhere is an error (std::invalid_argument
// naming the template line), so the template and the code filling it cannot drift apart
// silently.
//
//   TemplateValues v;
//   v.set("title", "Results");
//   v.addItem("rows").set("n", "1");
//   renderTemplate("# {{title}}\n{{#rows}}\n- {{n}}\n{{/rows}}\n", v);  // "# Results\n- 1\n"

#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace sc::study {

class TemplateValues {
 public:
  // Only text: numbers are formatted by the caller (see format.h), so each is printed the
  // way its report wants it.
  TemplateValues& set(const std::string& name, std::string value);
  // A flag: "1" when on, "" when off (for {{#name}} and {{^name}}).
  TemplateValues& setFlag(const std::string& name, bool on);
  // Declares the list `name` (empty until items are added).
  TemplateValues& setList(const std::string& name);
  // Appends an item to the list `name` (declaring it); the reference stays valid until the
  // next item is added to the same list.
  TemplateValues& addItem(const std::string& name);

  const std::string* value(const std::string& name) const;                 // nullptr if unset
  const std::vector<TemplateValues>* list(const std::string& name) const;  // nullptr if unset

 private:
  std::map<std::string, std::string> values_;
  std::map<std::string, std::vector<TemplateValues>> lists_;
};

// Throws std::invalid_argument "<templateName>:<line>: ..." for an unknown name, a list used
// as a value, an unclosed or mismatched section, or a malformed tag.
std::string renderTemplate(std::string_view text, const TemplateValues& values,
                           std::string_view templateName = "template");

}  // namespace sc::study
