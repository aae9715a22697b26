#include "cli.hpp"

#include "io.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string_view>

namespace pendulum::cli {

std::string Range::text() const {
  return std::string(whole ? "an integer in " : "in ") + (low_open ? "(" : "[") +
         format_number(low) + ", " + format_number(high) + (high_open ? ")" : "]");
}

double parse_number(const std::string& name, const std::string& text, const Range& range) {
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  const bool number = !text.empty() && end == text.c_str() + text.size() && std::isfinite(value);
  const bool inside = (range.low_open ? value > range.low : value >= range.low) &&
                      (range.high_open ? value < range.high : value <= range.high);
  if (!number || !inside || (range.whole && value != std::floor(value))) {
    throw CLI::ValidationError(name + " must be " + range.text() + ", got " + text);
  }
  return value;
}

std::string format_number(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", value);
  return text;
}

CLI::Validator non_empty() {
  return {[](const std::string& value) { return value.empty() ? "must not be empty" : ""; }, "",
          "non-empty"};
}

void configure(CLI::App& app) {
  app.get_formatter()->label("Usage", "usage");
  app.set_version_flag("--version", app.get_name() + " " + AMPC_VERSION + " (ampc)");
}

namespace {

// CLI11 says "The following argument was not expected: …" of both an unknown option and a stray
// positional argument; the programs take no positional arguments, so name the first one as what
// it is.
std::string describe_extra(const std::string& word) {
  const bool option = word.size() > 1 && word[0] == '-' && !(word[1] >= '0' && word[1] <= '9');
  if (option) return "unknown option " + word.substr(0, word.find('='));
  return "unexpected positional argument '" + word + "' (the program takes only options)";
}

}  // namespace

int run(CLI::App& app, int argc, const char* const* argv, const std::function<int()>& body) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    const auto extras = app.remaining();
    const std::string what = dynamic_cast<const CLI::ExtrasError*>(&e) != nullptr && !extras.empty()
                                 ? describe_extra(extras.front())
                                 : e.what();
    std::fprintf(stderr, "%s: %s\nusage: %s [OPTIONS]; run %s --help for the options\n",
                 app.get_name().c_str(), what.c_str(), app.get_name().c_str(),
                 app.get_name().c_str());
    return usage_error;
  }
  try {
    return body();
  } catch (const io::Error& e) {
    std::fprintf(stderr, "%s: %s\n", app.get_name().c_str(), e.what());
    return failure;
  }
}

}  // namespace pendulum::cli
