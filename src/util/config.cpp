#include "the_sean/util/config.hpp"

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "the_sean/util/parse.hpp"

namespace the_sean {
namespace internal {
namespace {

[[noreturn]] void TypeError(const YAML::Node& n, const std::string& key_path, const char* expected) {
  std::string got;
  if (n.IsScalar()) {
    got = "'" + n.Scalar() + "'";
  } else if (n.IsSequence()) {
    got = "a list";
  } else if (n.IsMap()) {
    got = "a mapping";
  } else {
    got = "nothing";
  }
  TSB_THROW(ConfigError, "config key '{}': expected {}, got {}", key_path, expected, got);
}

template <typename Int>
Int ReadInt(const YAML::Node& n, const std::string& key_path) {
  if (!n.IsScalar()) TypeError(n, key_path, "an integer");
  Int v{};
  const std::string& s = n.Scalar();
  const char* e = ParseInt(s.data(), s.data() + s.size(), &v);
  if (e == nullptr || e != s.data() + s.size()) TypeError(n, key_path, "an integer");
  return v;
}

double ReadDouble(const YAML::Node& n, const std::string& key_path) {
  if (!n.IsScalar()) TypeError(n, key_path, "a number");
  double v = 0.0;
  const std::string& s = n.Scalar();
  // No option is meant to be infinite or NaN, and range checks written as `x > 0` pass +inf (and
  // some consumers size buffers from the value): non-finite numbers are a type error here.
  if (!ParseDouble(s, &v) || !std::isfinite(v)) TypeError(n, key_path, "a finite number");
  return v;
}

}  // namespace

void ReadScalar(const YAML::Node& n, const std::string& key_path, bool* v) {
  if (!n.IsScalar()) TypeError(n, key_path, "true or false");
  const std::string& s = n.Scalar();
  if (s == "true" || s == "True" || s == "TRUE") {
    *v = true;
  } else if (s == "false" || s == "False" || s == "FALSE") {
    *v = false;
  } else {
    TypeError(n, key_path, "true or false");
  }
}
void ReadScalar(const YAML::Node& n, const std::string& key_path, int* v) { *v = ReadInt<int>(n, key_path); }
void ReadScalar(const YAML::Node& n, const std::string& key_path, int64_t* v) {
  *v = ReadInt<int64_t>(n, key_path);
}
void ReadScalar(const YAML::Node& n, const std::string& key_path, double* v) { *v = ReadDouble(n, key_path); }
void ReadScalar(const YAML::Node& n, const std::string& key_path, std::string* v) {
  if (!n.IsScalar()) TypeError(n, key_path, "a string");
  *v = n.Scalar();
}
void ReadScalar(const YAML::Node& n, const std::string& key_path, std::vector<double>* v) {
  if (!n.IsSequence()) TypeError(n, key_path, "a list of numbers");
  v->clear();
  for (std::size_t i = 0; i < n.size(); ++i) v->push_back(ReadDouble(n[i], fmt::format("{}[{}]", key_path, i)));
}
void ReadScalar(const YAML::Node& n, const std::string& key_path, std::vector<int>* v) {
  if (!n.IsSequence()) TypeError(n, key_path, "a list of integers");
  v->clear();
  for (std::size_t i = 0; i < n.size(); ++i) v->push_back(ReadInt<int>(n[i], fmt::format("{}[{}]", key_path, i)));
}
void ReadScalar(const YAML::Node& n, const std::string& key_path, std::vector<std::string>* v) {
  if (!n.IsSequence()) TypeError(n, key_path, "a list of strings");
  v->clear();
  for (std::size_t i = 0; i < n.size(); ++i) {
    if (!n[i].IsScalar()) TypeError(n[i], fmt::format("{}[{}]", key_path, i), "a string");
    v->push_back(n[i].Scalar());
  }
}

std::string ScalarText(const YAML::Node& n) { return n.IsScalar() ? n.Scalar() : std::string(); }

void EmitValue(YAML::Emitter& out, bool v) { out << (v ? "true" : "false"); }
void EmitValue(YAML::Emitter& out, int v) { out << v; }
void EmitValue(YAML::Emitter& out, int64_t v) { out << static_cast<long long>(v); }
// Shortest representation that parses back to the same double (fmt's Dragonbox).
void EmitValue(YAML::Emitter& out, double v) { out << fmt::format("{}", v); }
void EmitValue(YAML::Emitter& out, const std::string& v) { out << YAML::DoubleQuoted << v; }
void EmitValue(YAML::Emitter& out, const std::vector<double>& v) {
  out << YAML::Flow << YAML::BeginSeq;
  for (double x : v) out << fmt::format("{}", x);
  out << YAML::EndSeq;
}
void EmitValue(YAML::Emitter& out, const std::vector<int>& v) {
  out << YAML::Flow << YAML::BeginSeq;
  for (int x : v) out << x;
  out << YAML::EndSeq;
}
void EmitValue(YAML::Emitter& out, const std::vector<std::string>& v) {
  out << YAML::Flow << YAML::BeginSeq;
  for (const auto& x : v) out << YAML::DoubleQuoted << x;
  out << YAML::EndSeq;
}

}  // namespace internal

YamlLoader::YamlLoader(const YAML::Node& node, std::string path) : node_(node), path_(std::move(path)) {
  if (node_ && !node_.IsNull() && !node_.IsMap()) {
    TSB_THROW(ConfigError, "config key '{}' must be a mapping of keys to values",
              path_.empty() ? std::string("(top level)") : path_);
  }
}

YAML::Node YamlLoader::Get(const char* key) const {
  if (!node_ || !node_.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
  const YAML::Node& const_node = node_;
  YAML::Node n = const_node[key];
  if (n && n.IsNull()) return YAML::Node(YAML::NodeType::Undefined);
  return n;
}

void YamlLoader::Finish() const {
  if (!node_ || !node_.IsMap()) return;
  for (auto it = node_.begin(); it != node_.end(); ++it) {
    const std::string key = it->first.Scalar();
    bool ok = false;
    for (const auto& k : known_) ok = ok || (k == key);
    if (!ok) {
      std::string allowed;
      for (const auto& k : known_) allowed += (allowed.empty() ? "" : ", ") + k;
      TSB_THROW(ConfigError, "unknown config key '{}'; allowed keys{} are: {}", JoinKey(path_, key),
                path_.empty() ? std::string() : " in '" + path_ + "'", allowed);
    }
  }
}

YAML::Node LoadYamlFile(const std::string& file) {
  std::ifstream in(file);
  if (!in) TSB_THROW(IoError, "cannot open config file '{}'", file);
  std::stringstream ss;
  ss << in.rdbuf();
  try {
    return YAML::Load(ss.str());
  } catch (const YAML::Exception& e) {
    TSB_THROW(ConfigError, "{}: YAML syntax error at line {}, column {}: {}", file, e.mark.line + 1,
              e.mark.column + 1, e.msg);
  }
}

}  // namespace the_sean
