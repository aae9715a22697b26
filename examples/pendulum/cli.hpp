// The command line of the example programs (pendulum_demo, pendulum_fuzzy, pendulum_tuning):
// numeric options with an accepted range that --help shows and the error message names, usage
// errors reported as such with exit code 2, --version, and exit code 1 for I/O errors (io.hpp).
//
// Built on CLI11 rather than Boost.Program_options: CLI11 is header-only (Program_options is a
// compiled Boost library to link), and its validators and sets of accepted values appear in
// --help without extra code. Only cli.cpp includes it: CLI11's header and the instances of its
// parser cost ≈ 8 s of compile time in every file that uses them.
#pragma once

#include <array>
#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

namespace CLI {
class App;
}  // namespace CLI

namespace pendulum::cli {

/// Exit codes of the example programs.
enum ExitCode : int {
  success = 0,      ///< also after --help and --version
  failure = 1,      ///< an I/O error or a failed run
  usage_error = 2,  ///< a malformed command line
};

/// The values a numeric option accepts: an interval whose ends may be open, and optionally
/// integers only. Non-finite numbers are never accepted.
struct Range {
  double low;
  double high;
  bool low_open = false;
  bool high_open = false;
  bool integer = false;

  /// The range as --help and the messages write it: "in (0, 3600]", "an integer in [1, 100]".
  [[nodiscard]] std::string text() const;
};

/// %g of @p value, as --help shows defaults and ranges.
[[nodiscard]] std::string format_number(double value);

/// The options of one program and the parse of its command line.
class Parser {
 public:
  /// @p name is the program's, for the usage, the messages and --version.
  Parser(const std::string& name, const std::string& description);
  ~Parser();
  Parser(const Parser&) = delete;
  Parser& operator=(const Parser&) = delete;

  /// A numeric option: its value goes to @p target (an arithmetic type or std::optional of one)
  /// when it is in @p range, else the usage error "<name> must be <range>, got <value>".
  /// --help shows @p type, the range and, unless @p target is an optional, its current value as
  /// the default.
  template <typename T>
  void number(const std::string& name, T& target, const Range& range, const std::string& type,
              const std::string& help) {
    std::string default_text;
    if constexpr (std::is_arithmetic_v<T>)
      default_text = format_number(static_cast<double>(target));
    add_number(
        name,
        [&target](double value) {
          if constexpr (std::is_arithmetic_v<T>) {
            target = static_cast<T>(value);
          } else {
            target = static_cast<typename T::value_type>(value);
          }
        },
        range, type, help, default_text);
  }

  /// An option whose value is one of @p names, handed to @p set. --help lists the names and
  /// @p default_text; an empty @p default_text makes the option required.
  void choice(const std::string& name, const std::vector<std::string>& names,
              std::function<void(const std::string&)> set, const std::string& default_text,
              const std::string& help);

  /// An option that picks one element of @p all by its name, to_string(element), or all of them
  /// with "all" (the default); the choice goes to @p target.
  template <typename T, std::size_t N>
  void choice_or_all(const std::string& name, std::vector<T>& target, const std::array<T, N>& all,
                     const std::string& help) {
    std::vector<std::string> names;
    for (const T item : all) names.emplace_back(to_string(item));
    names.emplace_back("all");
    choice(
        name, names,
        [&target, all](const std::string& chosen) {
          target.assign(all.begin(), all.end());
          for (const T item : all) {
            if (chosen == to_string(item)) target = {item};
          }
        },
        "all", help);
  }

  /// An output directory (not empty); --help shows the current value of @p target as default.
  void directory(const std::string& name, std::string& target, const std::string& help);

  /// A path (not empty) that --help shows as @p type ("DIR", "FILE"), with the current value of
  /// @p target as default.
  void path(const std::string& name, std::string& target, const std::string& type,
            const std::string& help);

  /// A flag without a value.
  void flag(const std::string& name, bool& target, const std::string& help);

  /// Text after the options in --help.
  void footer(const std::string& text);

  /// Parses the command line, then runs @p body and returns its exit code; an I/O error
  /// (pendulum::io::Error) in @p body is printed as "<program>: <what>" and returns failure.
  /// --help and --version print to stdout and return success without running @p body; a
  /// malformed command line prints what is wrong and the usage to stderr and returns
  /// usage_error.
  int run(int argc, const char* const* argv, const std::function<int()>& body);

 private:
  void add_number(const std::string& name, std::function<void(double)> set, const Range& range,
                  const std::string& type, const std::string& help,
                  const std::string& default_text);

  std::unique_ptr<CLI::App> app_;
};

}  // namespace pendulum::cli
