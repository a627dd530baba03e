#pragma once
/// \file
/// Typed exceptions of the library. Library code throws; only apps/ map them to exit codes
/// (UsageError and ConfigError -> 2, everything else -> 1). Messages are one line, formatted
/// with fmt, and name the offending file, key or value.

#include <fmt/format.h>

#include <stdexcept>
#include <string>

namespace the_sean {

/// Base class of every error the library reports to a user.
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& what) : std::runtime_error(what) {}
};

/// Wrong command-line usage (unknown method, missing argument, inconsistent flags).
class UsageError : public Error {
 public:
  using Error::Error;
};

/// Invalid configuration: unknown YAML key, wrong type, value out of its allowed range.
class ConfigError : public Error {
 public:
  using Error::Error;
};

/// Input data that cannot be used: malformed file, wrong layout/dtype, unsorted events, ...
class DataError : public Error {
 public:
  using Error::Error;
};

/// A file or directory that cannot be opened, read or written.
class IoError : public DataError {
 public:
  using DataError::DataError;
};

/// A requested feature that does not exist (yet). Never used for a silent fallback.
class NotImplementedError : public Error {
 public:
  using Error::Error;
};

/// Broken internal invariant (a bug, not a user error); carries file:line.
class InternalError : public Error {
 public:
  using Error::Error;
};

}  // namespace the_sean

/// Throws `Type` with an fmt-formatted message.
#define TSB_THROW(Type, ...) throw Type(fmt::format(__VA_ARGS__))

/// Throws `Type(fmt::format(...))` unless `cond` holds.
#define TSB_ENSURE(cond, Type, ...) \
  do {                              \
    if (!(cond)) {                  \
      TSB_THROW(Type, __VA_ARGS__); \
    }                               \
  } while (0)

/// Internal invariant check, active in all build types; throws InternalError with file:line.
#define TSB_ASSERT(cond)                                                                     \
  do {                                                                                       \
    if (!(cond)) {                                                                           \
      throw ::the_sean::InternalError(                                                       \
          fmt::format("internal error: '{}' failed at {}:{}", #cond, __FILE__, __LINE__)); \
    }                                                                                        \
  } while (0)
