// The one command-line parser of every command: options declared with their
// handlers, called in the order the arguments come.
#pragma once

#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace tl::cli {

/// Bad input found on the command line or after it (exit 2), printed after the
/// command's prefix ("tractionlab: ...").
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A malformed command line (exit 2); run, compare and check print the usage after it.
class UsageError : public InputError {
 public:
  using InputError::InputError;
};

class OptionParser {
 public:
  /// How an option's value may be given besides "--name VALUE".
  enum Form : unsigned {
    Separate = 0,
    Inline = 1,    ///< --name=VALUE
    Attached = 2,  ///< -jVALUE (a short option directly followed by a value not starting with '-')
  };
  using ValueHandler = std::function<void(const std::string& option, const std::string& value)>;

  /// `context` ends the message for an unknown option: "unknown option '--x'" + context.
  explicit OptionParser(std::string context = "") : context_(std::move(context)) {}
  OptionParser& flag(const std::string& name, std::function<void()> on);
  /// The handler gets the option as typed (for its messages) and its value.
  OptionParser& value(const std::string& name, ValueHandler on, unsigned forms = Separate);
  /// Arguments that are not options (the empty string included).
  OptionParser& positional(std::function<void(const std::string&)> on);

  /// Parse argv[first], ..., argv[argc - 1]. Throws UsageError: "unknown option 'X'"
  /// (+ context), "X needs a value"; handlers may throw their own errors.
  void parse(int argc, char** argv, int first) const;

 private:
  struct Option {
    std::string name;
    bool takes_value = false;
    unsigned forms = Separate;
    std::function<void()> on_flag;
    ValueHandler on_value;
  };
  std::string context_;
  std::vector<Option> options_;
  std::function<void(const std::string&)> positional_;
};

}  // namespace tl::cli
