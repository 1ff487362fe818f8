#include "tankside/core/params/preset_file.h"

#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <system_error>

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include "tankside/core/model/input_file.h"
#include "tankside/core/model/output_file.h"

namespace tankside::core {

namespace {

// Parameter names have at most a few dots; deeper nesting is a mistake or an alias that
// refers to itself (`a: &a` / `  b: *a`), which would otherwise be walked without end.
constexpr int kMaxPresetDepth = 8;
// Entries visited in one preset, aliases counted each time they are used: a handful of
// aliases to aliases must not make a small file cost an exponential walk.
constexpr std::size_t kMaxPresetEntries = 10000;

class PresetParser {
 public:
  PresetParser(const ParameterRegistry& registry, std::string_view source)
      : registry_(registry), source_(source) {}

  void walk(const YAML::Node& node, const std::string& prefix, int depth) {
    for (auto it = node.begin(); it != node.end(); ++it) {
      const YAML::Node key_node = it->first;  // copies: the iterator hands out temporaries
      const YAML::Node value_node = it->second;
      const int line = key_node.Mark().line + 1;
      if (++entries_ > kMaxPresetEntries) {
        fail(line, "more than " + std::to_string(kMaxPresetEntries) +
                       " entries (aliases counted where used); not a preset");
      }
      if (!key_node.IsScalar() || key_node.Scalar().empty()) fail(line, "a key must be a name");
      const std::string key = prefix.empty() ? key_node.Scalar() : prefix + "." + key_node.Scalar();
      if (value_node.IsMap()) {
        if (depth + 1 >= kMaxPresetDepth) {
          fail(line, excerpt(key, 60) + ": nested deeper than " + std::to_string(kMaxPresetDepth) +
                         " levels (an alias that contains itself?)");
        }
        walk(value_node, key, depth + 1);
        continue;
      }
      if (!registry_.contains(key)) {
        try {
          registry_.spec(key);  // builds the message with its suggestion
        } catch (const ParameterError& e) {
          fail(line, e.what());
        }
      }
      if (!seen_.insert(key).second) fail(line, excerpt(key, 60) + ": set twice in this file");
      if (value_node.IsNull()) fail(line, excerpt(key, 60) + ": no value given");
      if (!value_node.IsScalar()) fail(line, excerpt(key, 60) + ": expected a single value, not a list or mapping");
      const ParameterSpec spec = registry_.spec(key);
      ParameterValue value;
      try {
        value = parseParameterValue(spec, value_node.Scalar());
      } catch (const ParameterError& e) {
        fail(line, e.what());
      }
      if (auto reason = registry_.check(key, value)) fail(line, *reason);
      values_.emplace_back(key, std::move(value));
    }
  }

  std::vector<std::pair<std::string, ParameterValue>> take() { return std::move(values_); }

  [[noreturn]] void fail(int line, const std::string& reason) const {
    // Whatever built the reason, one line of a message stays readable.
    throw PresetError(std::string(source_) + ":" + std::to_string(line) + ": " + excerpt(reason, 180));
  }

 private:
  const ParameterRegistry& registry_;
  std::string_view source_;
  std::set<std::string> seen_;
  std::size_t entries_ = 0;
  std::vector<std::pair<std::string, ParameterValue>> values_;
};

// Where each document of a YAML stream starts, without building any node. yaml-cpp 0.7's
// LoadAll loops for ever on a token that cannot start a value (a ',' outside [ ] or { }): it
// ends an empty document without consuming it and starts the next one at the same place.
// Every document here must start past the previous one, so the walk is linear in the file.
class DocumentStarts : public YAML::EventHandler {
 public:
  struct Start {
    std::size_t pos = 0;
    int line = 0;
  };
  void OnDocumentStart(const YAML::Mark& mark) override { last_ = {static_cast<std::size_t>(mark.pos), mark.line}; }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t, const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}
  const Start& last() const { return last_; }

 private:
  Start last_;
};

// Throws through `parser` unless `text` is at most one YAML document that the parser gets
// through; YAML::Exception is left to the caller.
void checkOneDocument(const std::string& text, const PresetParser& parser) {
  std::istringstream in(text);
  YAML::Parser yaml(in);
  DocumentStarts starts;
  std::size_t documents = 0;
  std::optional<DocumentStarts::Start> previous;
  int second_line = 0;
  while (yaml.HandleNextDocument(starts)) {
    if (previous && starts.last().pos <= previous->pos) {
      parser.fail(starts.last().line + 1,
                  "YAML syntax: a token that cannot start a value (a ',' outside [ ] or { }?)");
    }
    previous = starts.last();
    if (++documents == 2) second_line = starts.last().line + 1;
  }
  if (documents > 1) {
    parser.fail(second_line, "a second YAML document ('---'): a preset is one document, " +
                                 std::to_string(documents) + " found");
  }
}

std::string quoteText(const std::string& text) {
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

std::string describeRange(const ParameterSpec& spec) {
  std::ostringstream out;
  if (!spec.unit.empty()) out << spec.unit;
  if (spec.minimum || spec.maximum) {
    if (!spec.unit.empty()) out << ", ";
    out << (spec.minimum ? formatParameterValue(*spec.minimum) : "")
        << ".." << (spec.maximum ? formatParameterValue(*spec.maximum) : "");
    if (spec.sentinel) out << " or " << formatParameterValue(*spec.sentinel);
  }
  if (!spec.choices.empty()) {
    for (std::size_t i = 0; i < spec.choices.size(); ++i) out << (i ? "|" : "") << spec.choices[i];
  }
  return out.str();
}

}  // namespace

std::vector<std::pair<std::string, ParameterValue>> parsePreset(const ParameterRegistry& registry,
                                                                std::string_view text,
                                                                std::string_view source_name) {
  PresetParser parser(registry, source_name);
  YAML::Node root;
  try {
    const std::string copy(text);
    checkOneDocument(copy, parser);
    root = YAML::Load(copy);
  } catch (const YAML::Exception& e) {
    parser.fail(e.mark.line + 1, "YAML syntax: " + excerpt(e.msg, 120));
  }
  if (root.IsNull()) return {};  // an empty preset sets nothing
  if (!root.IsMap()) {
    parser.fail(root.Mark().line + 1, "a preset is a mapping of parameter names to values");
  }
  try {
    parser.walk(root, "", 0);
  } catch (const YAML::Exception& e) {
    parser.fail(e.mark.line + 1, "YAML: " + excerpt(e.msg, 120));
  }
  return parser.take();
}

std::size_t loadPresetFile(ParameterRegistry& registry, const std::filesystem::path& path) {
  std::string text;
  try {
    text = readInputFile(path, "preset", kMaxTextFileBytes);
  } catch (const InputFileError& e) {
    // A refusal of the file as a whole names no line: "PATH: reason".
    throw PresetError(e.what());
  }
  const auto values = parsePreset(registry, text, path.string());
  registry.setAll(values);
  return values.size();
}

std::string formatPreset(const ParameterRegistry& registry, bool only_changed) {
  const auto values = registry.values();
  std::map<std::string, std::vector<ParameterSpec>> by_top_group;
  for (const ParameterSpec& spec : registry.specs()) {
    if (only_changed && values.at(spec.name) == spec.default_value) continue;
    const auto dot = spec.name.find('.');
    by_top_group[dot == std::string::npos ? std::string() : spec.name.substr(0, dot)].push_back(spec);
  }
  std::ostringstream out;
  out << "# Tankside parameter preset\n";
  for (const auto& [group, specs] : by_top_group) {
    const bool nested = !group.empty();
    if (nested) out << "\n" << group << ":\n";
    for (const ParameterSpec& spec : specs) {
      const std::string key = nested ? spec.name.substr(group.size() + 1) : spec.name;
      const ParameterValue& v = values.at(spec.name);
      const std::string text = spec.type == ParameterType::kText
                                   ? quoteText(std::get<std::string>(v))
                                   : formatParameterValue(v);
      out << (nested ? "  " : "") << key << ": " << text << "  # " << spec.description;
      const std::string range = describeRange(spec);
      if (!range.empty()) out << " [" << range << "]";
      out << "\n";
    }
  }
  return out.str();
}

void savePresetFile(const ParameterRegistry& registry, const std::filesystem::path& path,
                    bool only_changed, const std::vector<std::filesystem::path>& inputs) {
  const std::string text = formatPreset(registry, only_changed);
  try {
    writeOutputFile(path, text, inputs, "preset");
  } catch (const OutputFileError& e) {
    throw PresetError(e.what());
  }
}

}  // namespace tankside::core
