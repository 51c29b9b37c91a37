#include "terminal.hpp"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <memory>
#include <string>

namespace rfidslam::app {

ProgressFn terminal_progress() {
  if (isatty(STDERR_FILENO) == 0) return [](std::size_t, std::size_t, std::string_view) {};
  auto last = std::make_shared<std::chrono::steady_clock::time_point>();
  return [last](std::size_t done, std::size_t total, std::string_view what) {
    const auto now = std::chrono::steady_clock::now();
    const bool finished = total > 0 && done >= total;
    if (!finished && now - *last < std::chrono::milliseconds(100)) return;
    *last = now;
    const int width = 30;
    const double share = total > 0 ? static_cast<double>(done) / static_cast<double>(total) : 0.0;
    const int filled = static_cast<int>(share * width);
    std::string bar(static_cast<std::size_t>(filled), '#');
    bar.resize(static_cast<std::size_t>(width), '.');
    std::fprintf(stderr, "\r%.*s [%s] %zu/%zu", static_cast<int>(what.size()), what.data(),
                 bar.c_str(), done, total);
    if (finished) std::fprintf(stderr, "\n");
    std::fflush(stderr);
  };
}

}  // namespace rfidslam::app
