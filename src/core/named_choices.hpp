#pragma once
/// The one registry mechanism of named choices (a drag law, a damping model, a VTK format...):
/// each module declares its choices once, in enum order, and case-file parsing, error messages,
/// checkpoints and the docs check all read the same list. An unknown name fails listing the
/// valid ones.
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <initializer_list>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core/error.hpp"

namespace pebsim {

template <typename Enum>
class NamedChoices {
 public:
  /// `what`: the choice's name in messages ("drag law"); `entries`: every value with its name.
  NamedChoices(std::string what, std::initializer_list<std::pair<Enum, const char*>> entries)
      : what_(std::move(what)) {
    for (const auto& [value, name] : entries) {
      values_.push_back(value);
      names_.emplace_back(name);
    }
  }
  const std::string& what() const { return what_; }
  /// The names, in declaration order.
  const std::vector<std::string>& names() const { return names_; }
  /// "a, b, c" (for messages and docs).
  std::string listed() const { return fmt::format("{}", fmt::join(names_, ", ")); }
  const std::string& name(Enum value) const {
    for (std::size_t k = 0; k < values_.size(); ++k)
      if (values_[k] == value) return names_[k];
    throw std::logic_error("NamedChoices: a value without a name in " + what_);
  }
  /// Throws pebsim::Error "unknown <what> '<name>'; valid: a, b" for a name not registered.
  Enum from_name(std::string_view name) const {
    for (std::size_t k = 0; k < names_.size(); ++k)
      if (names_[k] == name) return values_[k];
    fail("unknown {} '{}'; valid: {}", what_, name, listed());
  }

 private:
  std::string what_;
  std::vector<Enum> values_;
  std::vector<std::string> names_;
};

}  // namespace pebsim
