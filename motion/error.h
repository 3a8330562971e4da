// The one exception type of the motion library: bad input data, with its location.
#pragma once
#include <stdexcept>
#include <string>

namespace puppetry::motion {

// Thrown for malformed or impossible input (files, options, values). The message is complete
// ("file:line: what was expected"); the CLI prints it and exits with status 2.
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace puppetry::motion
