#pragma once

#include <stdexcept>
#include <string>

namespace tethys {

/// A specification that cannot be compiled: `where` names the link and key (or the YAML file,
/// line and column when it came from a file).
class SpecError : public std::runtime_error {
 public:
  SpecError(const std::string& where, const std::string& what)
      : std::runtime_error(where.empty() ? what : where + ": " + what),
        where_(where),
        what_(what) {}
  const std::string& where() const { return where_; }
  const std::string& message() const { return what_; }

 private:
  std::string where_, what_;
};

}  // namespace tethys
