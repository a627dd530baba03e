#include "the_sean/pipeline/presets.hpp"

#include <cstdlib>

#include "the_sean/util/error.hpp"
#include "the_sean/util/fs.hpp"

namespace the_sean {

std::string PresetText(const std::string& relative_path) {
  if (const char* dir = std::getenv("TSB_CONFIG_DIR"); dir != nullptr && *dir != '\0') {
    const std::string p = JoinPath(dir, relative_path);
    return FileExists(p) ? ReadFile(p) : std::string();
  }
  const auto& m = EmbeddedConfigs();
  const auto it = m.find(relative_path);
  return it == m.end() ? std::string() : it->second;
}

std::vector<std::string> MethodNames() {
  std::vector<std::string> names;
  for (const auto& [path, text] : EmbeddedConfigs()) {
    if (path.rfind("methods/", 0) == 0 && path.size() > 13) names.push_back(path.substr(8, path.size() - 13));
  }
  return names;
}

std::string DatasetFamily(DatasetFormat format) {
  switch (format) {
    case DatasetFormat::kDsec:
      return "dsec";
    case DatasetFormat::kMvsec:
      return "mvsec";
    case DatasetFormat::kRpg:
      return "rpg";
    case DatasetFormat::kAuto:
      break;
  }
  TSB_THROW(InternalError, "dataset family of an undetected format");
}

namespace {

void ApplyText(const std::string& text, const std::string& name, RunOptions* o) {
  YAML::Node node;
  try {
    node = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    TSB_THROW(ConfigError, "{}: YAML syntax error at line {}: {}", name, e.mark.line + 1, e.msg);
  }
  try {
    LoadOptions(node, o);
  } catch (const ConfigError& e) {
    throw ConfigError(fmt::format("{}: {}", name, e.what()));
  }
}

/// "a.b.c=value" -> {a: {b: {c: value}}}.
YAML::Node SetToNode(const std::string& set) {
  const std::size_t eq = set.find('=');
  TSB_ENSURE(eq != std::string::npos && eq > 0, UsageError, "--set '{}': expected key.path=value", set);
  const std::string key = set.substr(0, eq), value = set.substr(eq + 1);
  YAML::Node leaf;
  try {
    leaf = YAML::Load(value);
  } catch (const YAML::Exception&) {
    leaf = YAML::Node(value);
  }
  std::vector<std::string> parts;
  std::size_t b = 0;
  while (true) {
    const std::size_t d = key.find('.', b);
    parts.push_back(key.substr(b, d == std::string::npos ? std::string::npos : d - b));
    if (d == std::string::npos) break;
    b = d + 1;
  }
  YAML::Node node = leaf;
  for (auto it = parts.rbegin(); it != parts.rend(); ++it) {
    TSB_ENSURE(!it->empty(), UsageError, "--set '{}': empty key component", set);
    YAML::Node parent(YAML::NodeType::Map);
    parent[*it] = node;
    node = parent;
  }
  return node;
}

}  // namespace

ResolvedConfig ResolveRunOptions(const std::string& method, const std::string& family,
                                 const std::vector<std::string>& config_files, const std::vector<std::string>& sets) {
  ResolvedConfig r;
  const std::string method_file = "methods/" + method + ".yaml";
  const std::string method_text = PresetText(method_file);
  if (method_text.empty()) {
    std::string allowed;
    for (const auto& m : MethodNames()) allowed += (allowed.empty() ? "" : "|") + m;
    TSB_THROW(UsageError, "unknown method '{}'; allowed methods are {}", method, allowed);
  }
  ApplyText(method_text, "configs/" + method_file, &r.options);
  r.sources.push_back("configs/" + method_file);
  if (!family.empty()) {
    const std::string variant = EnumToString(r.options.mapping.method, MappingMethodNames());
    for (const std::string& f : {"mapping/" + variant + "_" + family + ".yaml", "datasets/" + family + ".yaml",
                                 "datasets/" + family + "_" + variant + ".yaml"}) {
      const std::string text = PresetText(f);
      if (text.empty()) continue;
      ApplyText(text, "configs/" + f, &r.options);
      r.sources.push_back("configs/" + f);
    }
    // The method preset has the last word on what defines the method (policy, representation).
    ApplyText(method_text, "configs/" + method_file, &r.options);
  }
  for (const auto& f : config_files) {
    ApplyText(ReadFile(f), f, &r.options);
    r.sources.push_back(f);
  }
  for (const auto& s : sets) {
    const YAML::Node node = SetToNode(s);
    try {
      LoadOptions(node, &r.options);
    } catch (const ConfigError& e) {
      throw ConfigError(fmt::format("--set {}: {}", s, e.what()));
    }
    r.sources.push_back("--set " + s);
  }
  CheckOptions(r.options);
  return r;
}

}  // namespace the_sean

namespace the_sean {

namespace {
struct SequenceConfigYaml {
  static constexpr bool kIsOptions = true;
  SequenceConfig* c;
  template <class V>
  void Visit(V& v) {
    v("name", c->name);
    v("dataset", c->dataset);
    v("path", c->path);
    v("gt", c->gt);
    v("calib", c->calib);
    v("window_absolute", c->window_absolute);
    v("window_start_s", c->window_start_s);
    v("window_end_s", c->window_end_s);
    v("twin_preset", c->twin_preset);
    v("paper_name", c->paper_name);
  }
  void Check(const std::string&) const {}
};
}  // namespace

SequenceConfig LoadSequenceConfig(const std::string& file_or_name) {
  std::string text, name = file_or_name;
  if (FileExists(file_or_name)) {
    text = ReadFile(file_or_name);
    const std::size_t slash = name.find_last_of('/');
    if (slash != std::string::npos) name = name.substr(slash + 1);
    if (name.size() > 5 && name.substr(name.size() - 5) == ".yaml") name = name.substr(0, name.size() - 5);
  } else {
    text = PresetText("sequences/" + file_or_name + ".yaml");
    if (text.empty()) {
      std::string allowed;
      for (const auto& n : SequenceConfigNames()) allowed += (allowed.empty() ? "" : "|") + n;
      TSB_THROW(UsageError, "sequence config '{}' is neither a file nor a known sequence ({})", file_or_name, allowed);
    }
  }
  SequenceConfig c;
  c.name = name;
  SequenceConfigYaml y{&c};
  YAML::Node node;
  try {
    node = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    TSB_THROW(ConfigError, "{}: YAML syntax error at line {}: {}", file_or_name, e.mark.line + 1, e.msg);
  }
  try {
    LoadOptions(node, &y);
  } catch (const ConfigError& e) {
    throw ConfigError(fmt::format("{}: {}", file_or_name, e.what()));
  }
  TSB_ENSURE(c.dataset == "rpg" || c.dataset == "mvsec" || c.dataset == "dsec", ConfigError,
             "{}: config key 'dataset' value '{}' is not allowed; allowed values are rpg|mvsec|dsec", file_or_name,
             c.dataset);
  TSB_ENSURE(!c.path.empty(), ConfigError, "{}: config key 'path' is required", file_or_name);
  TSB_ENSURE(c.window_end_s == 0.0 || c.window_end_s > c.window_start_s, ConfigError,
             "{}: window_end_s must be 0 or > window_start_s", file_or_name);
  return c;
}

std::vector<std::string> SequenceConfigNames() {
  std::vector<std::string> names;
  for (const auto& [path, text] : EmbeddedConfigs()) {
    if (path.rfind("sequences/", 0) == 0 && path.size() > 15) names.push_back(path.substr(10, path.size() - 15));
  }
  return names;
}

}  // namespace the_sean
