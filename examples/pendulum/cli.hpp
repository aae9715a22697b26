// The command-line conventions of the example programs (pendulum_demo, pendulum_fuzzy,
// pendulum_tuning), on top of CLI11: numeric options with an accepted range that --help shows
// and the error message names, usage errors reported as such with exit code 2, --version, and
// the exit code 1 for I/O errors (io.hpp).
//
// Why CLI11 and not Boost.Program_options: CLI11 is header-only (Program_options is the one
// Boost library the examples would have to link as a compiled library), and its validators and
// sets of accepted values appear in --help without extra code.
#pragma once

#include <CLI/CLI.hpp>

#include <array>
#include <cstddef>
#include <functional>
#include <string>
#include <type_traits>
#include <vector>

namespace pendulum::cli {

/// Exit codes of the example programs.
enum ExitCode : int {
  success = 0,      ///< also after --help and --version
  failure = 1,      ///< an I/O error or a failed run
  usage_error = 2,  ///< a malformed command line
};

/// The values a numeric option accepts: an interval whose ends may be open, and optionally whole
/// numbers only. Non-finite numbers are never accepted.
struct Range {
  double low;
  double high;
  bool low_open = false;
  bool high_open = false;
  bool whole = false;

  /// The range as --help and the messages write it: "in (0, 3600]", "an integer in [1, 100]".
  [[nodiscard]] std::string text() const;
};

/// Parses @p text as a number in @p range; throws CLI::ValidationError "<name> must be
/// <range.text()>, got <text>" otherwise (CLI11 reports it as a usage error).
[[nodiscard]] double parse_number(const std::string& name, const std::string& text,
                                  const Range& range);

/// %g of @p value, for defaults in --help.
[[nodiscard]] std::string format_number(double value);

/// Adds the numeric option @p name to @p app: its value goes to @p target (an arithmetic type or
/// std::optional of one) when it is in @p range; --help shows @p type, the range and, unless
/// @p target is an optional, its current value as the default.
template <typename T>
CLI::Option* add_number(CLI::App& app, const std::string& name, T& target, const Range& range,
                        const std::string& type, const std::string& help) {
  CLI::Option* option = app.add_option_function<std::string>(
      name,
      [&target, name, range](const std::string& text) {
        const double value = parse_number(name, text, range);
        if constexpr (std::is_arithmetic_v<T>) {
          target = static_cast<T>(value);
        } else {
          target = static_cast<typename T::value_type>(value);
        }
      },
      help);
  // A validator that only describes: the check is parse_number's, whose message names the range.
  option->type_name(type)->check(CLI::Validator(range.text()));
  if constexpr (std::is_arithmetic_v<T>) {
    option->default_str(format_number(static_cast<double>(target)));
  }
  return option;
}

/// Adds the option @p name that picks one element of @p all by its name, to_string(element), or
/// all of them with "all" (the default); the choice goes to @p target. --help lists the names.
template <typename T, std::size_t N>
CLI::Option* add_choice_or_all(CLI::App& app, const std::string& name, std::vector<T>& target,
                               const std::array<T, N>& all, const std::string& help) {
  std::vector<std::string> names;
  for (const T item : all) names.emplace_back(to_string(item));
  names.emplace_back("all");
  return app
      .add_option_function<std::string>(
          name,
          [&target, all](const std::string& chosen) {
            target.assign(all.begin(), all.end());
            for (const T item : all) {
              if (chosen == to_string(item)) target = {item};
            }
          },
          help)
      ->check(CLI::IsMember(names))
      ->default_str("all");
}

/// Refuses an empty value (e.g. --out "").
[[nodiscard]] CLI::Validator non_empty();

/// Sets the conventions on @p app: "usage:" in --help and --version printing the program's name
/// and the project version.
void configure(CLI::App& app);

/// Parses the command line into @p app's options, then runs @p body and returns its exit code;
/// an I/O error (pendulum::io::Error) in @p body is printed as "<program>: <what>" and returns
/// failure. --help and --version print to stdout and return success without running @p body;
/// a malformed command line prints what is wrong and the usage to stderr and returns
/// usage_error.
int run(CLI::App& app, int argc, const char* const* argv, const std::function<int()>& body);

}  // namespace pendulum::cli
