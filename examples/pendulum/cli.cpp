#include "cli.hpp"

#include "io.hpp"

#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <utility>

namespace pendulum::cli {

std::string Range::text() const {
  return std::string(integer ? "an integer in " : "in ") + (low_open ? "(" : "[") +
         format_number(low) + ", " + format_number(high) + (high_open ? ")" : "]");
}

std::string format_number(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", value);
  return text;
}

namespace {

// @p text as a number in @p range; otherwise throws the usage error "<name> must be <range>,
// got <text>". A ValidationError thrown by an option's callback reaches the caller of parse()
// as is, whereas a validator's message would get CLI11's "<name>: " in front.
double parse_number(const std::string& name, const std::string& text, const Range& range) {
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  const bool number = !text.empty() && end == text.c_str() + text.size() && std::isfinite(value);
  const bool inside = (range.low_open ? value > range.low : value >= range.low) &&
                      (range.high_open ? value < range.high : value <= range.high);
  if (!number || !inside || (range.integer && value != std::floor(value))) {
    throw CLI::ValidationError(name + " must be " + range.text() + ", got " + text);
  }
  return value;
}

// CLI11 says "The following argument was not expected: …" of both an unknown option and a stray
// positional argument; the programs take no positional arguments, so name the first one as what
// it is.
std::string describe_extra(const std::string& word) {
  const bool option = word.size() > 1 && word[0] == '-' && !(word[1] >= '0' && word[1] <= '9');
  if (option) return "unknown option " + word.substr(0, word.find('='));
  return "unexpected positional argument '" + word + "' (the program takes only options)";
}

}  // namespace

Parser::Parser(const std::string& name, const std::string& description)
    : app_(std::make_unique<CLI::App>(description, name)) {
  app_->get_formatter()->label("Usage", "usage");
  app_->set_version_flag("--version", name + " " + AMPC_VERSION + " (ampc)");
}

Parser::~Parser() = default;

void Parser::add_number(const std::string& name, std::function<void(double)> set,
                        const Range& range, const std::string& type, const std::string& help,
                        const std::string& default_text) {
  app_->add_option_function<std::string>(
          name,
          [name, range, set = std::move(set)](const std::string& text) {
            set(parse_number(name, text, range));
          },
          help)
      ->type_name(type)
      ->check(CLI::Validator(range.text()))  // describes only; parse_number checks
      ->default_str(default_text);
}

void Parser::choice(const std::string& name, const std::vector<std::string>& names,
                    std::function<void(const std::string&)> set, const std::string& default_text,
                    const std::string& help) {
  CLI::Option* option = app_->add_option_function<std::string>(name, std::move(set), help)
                            ->check(CLI::IsMember(names))
                            ->default_str(default_text);
  if (default_text.empty()) option->required();
}

void Parser::directory(const std::string& name, std::string& target, const std::string& help) {
  path(name, target, "DIR", help);
}

void Parser::path(const std::string& name, std::string& target, const std::string& type,
                  const std::string& help) {
  app_->add_option(name, target, help)
      ->type_name(type)
      ->check(CLI::Validator(
          [](const std::string& value) { return value.empty() ? "must not be empty" : ""; }, "",
          "non-empty"))
      ->capture_default_str();
}

void Parser::flag(const std::string& name, bool& target, const std::string& help) {
  app_->add_flag(name, target, help);
}

void Parser::footer(const std::string& text) {
  app_->footer(text);
}

int Parser::run(int argc, const char* const* argv, const std::function<int()>& body) {
  const std::string& name = app_->get_name();
  try {
    app_->parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app_->exit(e);  // --help, --version
    const auto extras = app_->remaining();
    const std::string what = dynamic_cast<const CLI::ExtrasError*>(&e) != nullptr && !extras.empty()
                                 ? describe_extra(extras.front())
                                 : e.what();
    std::fprintf(stderr, "%s: %s\nusage: %s [OPTIONS]; run %s --help for the options\n",
                 name.c_str(), what.c_str(), name.c_str(), name.c_str());
    return usage_error;
  }
  try {
    return body();
  } catch (const io::Error& e) {
    std::fprintf(stderr, "%s: %s\n", name.c_str(), e.what());
    return failure;
  }
}

}  // namespace pendulum::cli
