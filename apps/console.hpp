#pragma once
// What a command prints, the same for every command:
//   default      the summary on stdout; progress on stderr while it is a terminal;
//   --quiet      no summary and no progress: only warnings and errors, which --quiet never hides;
//   -v/--verbose progress also when stderr is a log or a pipe, as whole lines.
// On a terminal progress is one line rewritten with '\r'; elsewhere it is plain lines.

#include <CLI/CLI.hpp>

#include <unistd.h>

#include <cstdio>
#include <string>

namespace georeg::apps {

class Console {
 public:
  void add_flags(CLI::App& cmd) {
    cmd.add_flag("--quiet", quiet_, "No summary and no progress (warnings and errors still on stderr)");
    cmd.add_flag("-v,--verbose", verbose_, "Progress also when stderr is not a terminal, one line each");
  }

  bool quiet() const { return quiet_; }
  bool show_progress() const { return !quiet_ && (tty_ || verbose_); }

  void progress(const std::string& line) {
    if (!show_progress()) return;
    std::fprintf(stderr, tty_ ? "\r%s" : "%s\n", line.c_str());
    open_line_ = tty_;
  }
  void end_progress() {
    if (open_line_) std::fputc('\n', stderr);
    open_line_ = false;
  }
  void summary(const std::string& text) const {
    if (!quiet_) std::fputs(text.c_str(), stdout);
  }
  void warning(const std::string& text) {
    end_progress();
    std::fprintf(stderr, "warning: %s\n", text.c_str());
  }

 private:
  bool quiet_ = false, verbose_ = false, open_line_ = false;
  bool tty_ = ::isatty(2) != 0;
};

}  // namespace georeg::apps
