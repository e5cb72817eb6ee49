#pragma once
// The one error type for bad user input: a scene file, a --set override, a command-line argument or an
// input file. It names where (file:line:column, or the argument) and which key. The command line turns
// it into exit code 2.

#include <stdexcept>
#include <string>

namespace eyecatch {

class InputError : public std::runtime_error {
 public:
  // `where` is "path:line:column", "path", "--set" or "argument --name"; `key` the dotted key path or
  // empty; `problem` says what is wrong and, where it helps, what was expected.
  InputError(std::string where, std::string key, std::string problem);

  const std::string& where() const { return where_; }
  const std::string& key() const { return key_; }
  const std::string& problem() const { return problem_; }

 private:
  std::string where_;
  std::string key_;
  std::string problem_;
};

}  // namespace eyecatch
