#pragma once
// An error in a user's input file: names the file, the line, the key and the problem.
#include <stdexcept>
#include <string>

namespace cti {

// "file:line: key: problem" (no ":line" when it is 0, no "key: " when it is empty): how an
// InputError and an InputWarning read.
std::string input_message(const std::string& file, int line, const std::string& key, const std::string& problem);

class InputError : public std::runtime_error {
 public:
  InputError(std::string file, int line, std::string key, std::string problem);

  const std::string& file() const { return file_; }
  int line() const { return line_; }  // 1-based; 0 when unknown
  const std::string& key() const { return key_; }
  const std::string& problem() const { return problem_; }

 private:
  std::string file_, key_, problem_;
  int line_;
};

}  // namespace cti
