#pragma once
// The library's one exception type for a bad configuration value.
#include <stdexcept>
#include <string>
#include <utility>

namespace marsatt {

/// A configuration value out of its domain. setting() names the member at fault
/// ("final_time_s", "cvode.rtol", ...) so that a front end can point at its own key for it.
class InvalidSetting : public std::invalid_argument {
 public:
  InvalidSetting(std::string setting, const std::string& what)
      : std::invalid_argument(what), setting_(std::move(setting)) {}
  const std::string& setting() const { return setting_; }

 private:
  std::string setting_;
};

}  // namespace marsatt
