#pragma once
/// \file
/// Options of the SEAN trigger agents (paper section IV, table "Parameter Settings").

#include <string>

#include "the_sean/util/config.hpp"

namespace the_sean {

struct SeanOptions {
  static constexpr bool kIsOptions = true;
  template <class V>
  void Visit(V&) {}
  void Check(const std::string&) const {}
};

}  // namespace the_sean
