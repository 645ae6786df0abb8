#include "logging/logging.hpp"

#include <spdlog/pattern_formatter.h>
#include <spdlog/sinks/stdout_sinks.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <memory>

namespace situate::logging {
namespace {

constexpr const char* kEnv = "SITUATE_LOG_LEVEL";

// %* in the pattern: on a terminal the level's word before the message ("" at info); into the
// journal the syslog priority as sd-daemon(3) prefixes it ("<3>" for an error).
class LevelPrefix final : public spdlog::custom_flag_formatter {
 public:
  explicit LevelPrefix(bool journal) : journal_(journal) {}

  void format(const spdlog::details::log_msg& msg, const std::tm& /*time*/,
              spdlog::memory_buf_t& dest) override {
    const std::string_view text = journal_ ? priority(msg.level) : word(msg.level);
    dest.append(text.data(), text.data() + text.size());
  }
  std::unique_ptr<custom_flag_formatter> clone() const override {
    return std::make_unique<LevelPrefix>(journal_);
  }

 private:
  static std::string_view word(spdlog::level::level_enum l) {
    switch (l) {
      case spdlog::level::trace:
        return "trace: ";
      case spdlog::level::debug:
        return "debug: ";
      case spdlog::level::warn:
        return "warning: ";
      case spdlog::level::err:
        return "error: ";
      case spdlog::level::critical:
        return "critical: ";
      default:
        return "";
    }
  }
  static std::string_view priority(spdlog::level::level_enum l) {
    switch (l) {
      case spdlog::level::trace:
      case spdlog::level::debug:
        return "<7>";
      case spdlog::level::warn:
        return "<4>";
      case spdlog::level::err:
        return "<3>";
      case spdlog::level::critical:
        return "<2>";
      default:
        return "<6>";
    }
  }
  bool journal_;
};

bool env_level_set() {
  const char* v = std::getenv(kEnv);
  return v != nullptr && parse_level(v).has_value();
}

}  // namespace

std::optional<spdlog::level::level_enum> parse_level(std::string_view name) {
  if (name == "warning") return spdlog::level::warn;
  static constexpr std::array<std::string_view, 7> kNames = {"trace", "debug",    "info", "warn",
                                                             "error", "critical", "off"};
  for (std::size_t i = 0; i < kNames.size(); ++i)
    if (name == kNames[i]) return static_cast<spdlog::level::level_enum>(i);
  return std::nullopt;
}

std::string_view level_names() {
  return "trace, debug, info, warn, error, critical, off";
}

bool stderr_is_journal() {
  // systemd sets JOURNAL_STREAM to "DEVICE:INODE" of the stream it connected; a child whose
  // stderr was redirected elsewhere inherits the variable, so the stream itself is compared.
  const char* js = std::getenv("JOURNAL_STREAM");
  if (js == nullptr) return false;
  unsigned long long dev = 0;
  unsigned long long ino = 0;
  if (std::sscanf(js, "%llu:%llu", &dev, &ino) != 2) return false;
  struct stat st {};
  if (fstat(STDERR_FILENO, &st) != 0) return false;
  return st.st_dev == dev && st.st_ino == ino;
}

namespace {

std::unique_ptr<spdlog::formatter> formatter_for(Style style) {
  const bool journal = stderr_is_journal();
  auto formatter = std::make_unique<spdlog::pattern_formatter>();
  formatter->add_flag<LevelPrefix>('*', journal);
  if (journal)
    formatter->set_pattern("%*%v");
  else if (style.timestamps)
    formatter->set_pattern("%Y-%m-%dT%H:%M:%S.%e %n: %*%v");
  else
    formatter->set_pattern("%n: %*%v");
  return formatter;
}

}  // namespace

void init(const std::string& program, Style style) {
  auto logger =
      std::make_shared<spdlog::logger>(program, std::make_shared<spdlog::sinks::stderr_sink_mt>());
  logger->set_formatter(formatter_for(style));
  // A line is written whole as it is logged: the tests and the journal read it at once.
  logger->flush_on(spdlog::level::trace);
  logger->set_level(spdlog::level::info);
  spdlog::set_default_logger(logger);
  if (const char* v = std::getenv(kEnv); v != nullptr) {
    if (auto l = parse_level(v))
      logger->set_level(*l);
    else
      spdlog::warn("{}='{}' is not a level ({}); logging at info", kEnv, v, level_names());
  }
}

void set_style(Style style) {
  spdlog::default_logger()->set_formatter(formatter_for(style));
}

bool set_level(std::string_view name) {
  const auto l = parse_level(name);
  if (!l) return false;
  if (!env_level_set()) spdlog::set_level(*l);
  return true;
}

}  // namespace situate::logging
