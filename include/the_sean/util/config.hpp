#pragma once
/// \file
/// Options structs and the one strict YAML loader.
///
/// Every component has one options struct with in-class defaults and a `///` comment with units.
/// A struct opts in by declaring `static constexpr bool kIsOptions = true;` and two members:
///
///   template <class V> void Visit(V& v) {         // the single list of fields
///     v("decay_ms", decay_ms);                     // scalar, vector or nested options struct
///     v.Enum("mode", mode, ModeNames());           // enum with its name table
///   }
///   void Check(const std::string& path) const;     // throws ConfigError naming path.field
///
/// The same field list drives loading (YamlLoader: keys present override defaults, unknown keys
/// and wrong types are errors that name the key path and the allowed keys/values), writing of the
/// resolved config (YamlSaver) and validation (CheckOptions recurses into nested structs).

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <set>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "the_sean/util/error.hpp"

namespace the_sean {

template <typename E>
struct EnumName {
  E value;
  const char* name;
};
template <typename E>
using EnumNames = std::vector<EnumName<E>>;

/// Name of an enum value in its table ("?" if absent).
template <typename E>
const char* EnumToString(E value, const EnumNames<E>& names) {
  for (const auto& n : names) {
    if (n.value == value) return n.name;
  }
  return "?";
}

/// "a|b|c" list of the allowed names.
template <typename E>
std::string EnumAllowed(const EnumNames<E>& names) {
  std::string s;
  for (const auto& n : names) {
    if (!s.empty()) s += '|';
    s += n.name;
  }
  return s;
}

/// Parses an enum name or throws `Exc` ("<what> 'x': allowed values are a|b|c").
template <typename E, typename Exc = ConfigError>
E EnumFromString(const std::string& name, const EnumNames<E>& names, const std::string& what) {
  for (const auto& n : names) {
    if (name == n.name) return n.value;
  }
  TSB_THROW(Exc, "{} '{}' is not allowed; allowed values are {}", what, name, EnumAllowed(names));
}

template <typename T, typename = void>
struct IsOptions : std::false_type {};
template <typename T>
struct IsOptions<T, std::void_t<decltype(T::kIsOptions)>> : std::bool_constant<T::kIsOptions> {};

/// "a.b" joining of key paths ("" + "b" -> "b").
inline std::string JoinKey(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

namespace internal {
void ReadScalar(const YAML::Node& n, const std::string& key_path, bool* v);
void ReadScalar(const YAML::Node& n, const std::string& key_path, int* v);
void ReadScalar(const YAML::Node& n, const std::string& key_path, int64_t* v);
void ReadScalar(const YAML::Node& n, const std::string& key_path, double* v);
void ReadScalar(const YAML::Node& n, const std::string& key_path, std::string* v);
void ReadScalar(const YAML::Node& n, const std::string& key_path, std::vector<double>* v);
void ReadScalar(const YAML::Node& n, const std::string& key_path, std::vector<int>* v);
void ReadScalar(const YAML::Node& n, const std::string& key_path, std::vector<std::string>* v);
std::string ScalarText(const YAML::Node& n);
void EmitValue(YAML::Emitter& out, bool v);
void EmitValue(YAML::Emitter& out, int v);
void EmitValue(YAML::Emitter& out, int64_t v);
void EmitValue(YAML::Emitter& out, double v);
void EmitValue(YAML::Emitter& out, const std::string& v);
void EmitValue(YAML::Emitter& out, const std::vector<double>& v);
void EmitValue(YAML::Emitter& out, const std::vector<int>& v);
void EmitValue(YAML::Emitter& out, const std::vector<std::string>& v);
}  // namespace internal

/// Applies the keys of one YAML mapping onto an options struct (strict).
class YamlLoader {
 public:
  YamlLoader(const YAML::Node& node, std::string path);

  template <typename T>
  void operator()(const char* key, T& field) {
    known_.emplace_back(key);
    const YAML::Node n = Get(key);
    if (!n) return;
    if constexpr (IsOptions<T>::value) {
      YamlLoader child(n, JoinKey(path_, key));
      field.Visit(child);
      child.Finish();
    } else {
      internal::ReadScalar(n, JoinKey(path_, key), &field);
    }
  }

  template <typename E>
  void Enum(const char* key, E& field, const EnumNames<E>& names) {
    known_.emplace_back(key);
    const YAML::Node n = Get(key);
    if (!n) return;
    std::string s;
    internal::ReadScalar(n, JoinKey(path_, key), &s);
    field = EnumFromString(s, names, "config key '" + JoinKey(path_, key) + "' value");
  }

  /// Throws ConfigError for the first key of the mapping that no field claimed.
  void Finish() const;

 private:
  YAML::Node Get(const char* key) const;
  YAML::Node node_;
  std::string path_;
  std::vector<std::string> known_;
};

/// Writes an options struct as a YAML mapping.
class YamlSaver {
 public:
  explicit YamlSaver(YAML::Emitter& out) : out_(out) {}

  template <typename T>
  void operator()(const char* key, T& field) {
    out_ << YAML::Key << key << YAML::Value;
    if constexpr (IsOptions<T>::value) {
      out_ << YAML::BeginMap;
      field.Visit(*this);
      out_ << YAML::EndMap;
    } else {
      internal::EmitValue(out_, field);
    }
  }

  template <typename E>
  void Enum(const char* key, E& field, const EnumNames<E>& names) {
    out_ << YAML::Key << key << YAML::Value << EnumToString(field, names);
  }

 private:
  YAML::Emitter& out_;
};

/// Calls Check(path) on every nested options struct (depth first, parent first).
class CheckVisitor {
 public:
  explicit CheckVisitor(std::string path) : path_(std::move(path)) {}
  template <typename T>
  void operator()(const char* key, T& field) {
    if constexpr (IsOptions<T>::value) {
      const std::string p = JoinKey(path_, key);
      field.Check(p);
      CheckVisitor child(p);
      field.Visit(child);
    }
  }
  template <typename E>
  void Enum(const char*, E&, const EnumNames<E>&) {}

 private:
  std::string path_;
};

/// Validates an options struct and all nested ones; throws ConfigError.
template <typename T>
void CheckOptions(const T& options, const std::string& path = "") {
  options.Check(path);
  T copy = options;
  CheckVisitor v(path);
  copy.Visit(v);
}

/// Overlays the YAML mapping `node` (section path `path`) onto `options` (strict keys and types;
/// value ranges are validated separately by CheckOptions once all layers are applied).
template <typename T>
void LoadOptions(const YAML::Node& node, T* options, const std::string& path = "") {
  YamlLoader loader(node, path);
  options->Visit(loader);
  loader.Finish();
}

/// Reads a YAML file (ConfigError with file and line on syntax errors, IoError if unreadable).
YAML::Node LoadYamlFile(const std::string& file);

/// Overlays a YAML file onto `options` (strict). Errors are prefixed with the file name.
template <typename T>
void LoadOptionsFile(const std::string& file, T* options) {
  const YAML::Node node = LoadYamlFile(file);
  try {
    LoadOptions(node, options);
  } catch (const ConfigError& e) {
    throw ConfigError(fmt::format("{}: {}", file, e.what()));
  }
}

/// The resolved options as YAML text.
template <typename T>
std::string OptionsToYaml(const T& options) {
  YAML::Emitter out;
  out << YAML::BeginMap;
  T copy = options;
  YamlSaver saver(out);
  copy.Visit(saver);
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

namespace internal {
template <typename T>
std::string ValueText(const T& v) {
  if constexpr (std::is_same_v<T, bool>) {
    return v ? "true" : "false";
  } else if constexpr (std::is_arithmetic_v<T>) {
    return fmt::format("{}", v);
  } else {
    return "(value)";
  }
}
}  // namespace internal

}  // namespace the_sean

/// Ceres-style option checks for use in `Check(const std::string& path)`:
/// the message names the key path, the value and the violated rule, e.g.
/// "invalid option mapping.zncc_threshold = 1.5: must be <= 1".
#define TSB_CHECK_OPTION(cond, path, field, rule)                                          \
  do {                                                                                     \
    if (!(cond)) {                                                                         \
      throw ::the_sean::ConfigError(fmt::format("invalid option {} = {}: must be {}",      \
                                                ::the_sean::JoinKey(path, #field),         \
                                                ::the_sean::internal::ValueText(field), rule)); \
    }                                                                                      \
  } while (0)
#define TSB_CHECK_GT(path, field, bound) TSB_CHECK_OPTION((field) > (bound), path, field, "> " #bound)
#define TSB_CHECK_GE(path, field, bound) TSB_CHECK_OPTION((field) >= (bound), path, field, ">= " #bound)
#define TSB_CHECK_LT(path, field, bound) TSB_CHECK_OPTION((field) < (bound), path, field, "< " #bound)
#define TSB_CHECK_LE(path, field, bound) TSB_CHECK_OPTION((field) <= (bound), path, field, "<= " #bound)
#define TSB_CHECK_RANGE(path, field, lo, hi) \
  TSB_CHECK_OPTION((field) >= (lo) && (field) <= (hi), path, field, "in [" #lo ", " #hi "]")
/// An odd integer in [lo, hi] (filter kernels, patch sides).
#define TSB_CHECK_ODD_RANGE(path, field, lo, hi)                                      \
  TSB_CHECK_OPTION((field) >= (lo) && (field) <= (hi) && (field) % 2 == 1, path, field, \
                   "odd and in [" #lo ", " #hi "]")
