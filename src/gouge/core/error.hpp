// The one exception type of gouge. Anything a user can get wrong (configuration, mesh, parameters)
// and any run that cannot go on throws gouge::Error with a message that names what is wrong;
// the program turns it into a message and a non-zero exit status.
#pragma once

#include <fmt/format.h>

#include <stdexcept>
#include <string>
#include <utility>

namespace gouge {

class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& what) : std::runtime_error(what) {}
};

// Throws gouge::Error with a fmt-formatted message.
template <typename... Args>
[[noreturn]] void fail(fmt::format_string<Args...> format, Args&&... args) {
  throw Error(fmt::format(format, std::forward<Args>(args)...));
}

}  // namespace gouge
