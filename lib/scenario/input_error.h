// Bad input (scenario file, CLI flag, data file): the message names the file,
// the key and what was expected. The steplab command maps it to exit status 2
// before writing any output.
#ifndef STEPLAB_SCENARIO_INPUT_ERROR_H_
#define STEPLAB_SCENARIO_INPUT_ERROR_H_

#include <stdexcept>
#include <string>

namespace steplab::scenario {

class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace steplab::scenario

#endif  // STEPLAB_SCENARIO_INPUT_ERROR_H_
