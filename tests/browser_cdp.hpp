#pragma once
// A headless Chromium driven over the DevTools protocol through --remote-debugging-pipe (the
// browser reads commands from fd 3 and writes replies and events to fd 4, each a JSON text
// ended by a NUL byte), for tests/test_report_browser.cpp. No network, no extra package: the
// browser and this header.
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "results/json_io.hpp"

extern char** environ;

namespace smctune::browser_test {

namespace fs = std::filesystem;

/// The browser to run: $SMCTUNE_CHROMIUM, else chromium, chromium-browser or google-chrome on
/// PATH; nullopt when there is none.
inline std::optional<std::string> FindChromium() {
  if (const char* e = std::getenv("SMCTUNE_CHROMIUM"); e != nullptr && *e != '\0') return e;
  const char* path = std::getenv("PATH");
  std::string p = path != nullptr ? path : "";
  for (const char* name : {"chromium", "chromium-browser", "google-chrome"}) {
    std::size_t start = 0;
    while (start <= p.size()) {
      std::size_t end = p.find(':', start);
      if (end == std::string::npos) end = p.size();
      const std::string exe = (end > start ? p.substr(start, end - start) : ".") + "/" + name;
      if (::access(exe.c_str(), X_OK) == 0) return exe;
      start = end + 1;
    }
  }
  return std::nullopt;
}

class HeadlessBrowser {
 public:
  /// Starts the browser with a fresh profile in `profile` and its output in `log`.
  HeadlessBrowser(const std::string& exe, const fs::path& profile, const fs::path& log) {
    ::signal(SIGPIPE, SIG_IGN);  // a browser that died is a failed write, not a dead test
    int to_browser[2], from_browser[2];
    if (::pipe2(to_browser, O_CLOEXEC) != 0 || ::pipe2(from_browser, O_CLOEXEC) != 0)
      throw std::runtime_error("pipe2 failed");
    // Above 4, so that the child's dup2 onto 3 and 4 always makes a new, inheritable fd.
    const int child_in = ::fcntl(to_browser[0], F_DUPFD_CLOEXEC, 10);
    const int child_out = ::fcntl(from_browser[1], F_DUPFD_CLOEXEC, 10);
    ::close(to_browser[0]);
    ::close(from_browser[1]);
    write_fd_ = to_browser[1];
    read_fd_ = from_browser[0];
    std::vector<std::string> args = {exe,
                                     "--headless",
                                     "--no-sandbox",
                                     "--disable-gpu",
                                     "--disable-quic",
                                     "--no-first-run",
                                     "--disable-background-networking",
                                     "--disable-component-update",
                                     "--disable-sync",
                                     "--disable-extensions",
                                     "--remote-debugging-pipe",
                                     "--user-data-dir=" + profile.string(),
                                     "about:blank"};
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_adddup2(&fa, child_in, 3);
    posix_spawn_file_actions_adddup2(&fa, child_out, 4);
    posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&fa, 1, 2);
    const int rc = ::posix_spawn(&pid_, exe.c_str(), &fa, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&fa);
    ::close(child_in);
    ::close(child_out);
    if (rc != 0) throw std::runtime_error("cannot start " + exe);
  }

  ~HeadlessBrowser() {
    try {
      Send("Browser.close", Json::object(), "");
    } catch (const std::exception&) {
    }
    ::close(write_fd_);
    const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    int status = 0;
    while (::waitpid(pid_, &status, WNOHANG) == 0) {
      if (std::chrono::steady_clock::now() > end) {
        ::kill(pid_, SIGKILL);
        ::waitpid(pid_, &status, 0);
        break;
      }
      ::usleep(50000);
    }
    ::close(read_fd_);
  }
  HeadlessBrowser(const HeadlessBrowser&) = delete;
  HeadlessBrowser& operator=(const HeadlessBrowser&) = delete;

  /// Sends a command and returns its "result"; events that arrive meanwhile go to events().
  /// Throws on an error reply or when no reply comes within `timeout_s`.
  Json Call(const std::string& method, const Json& params = Json::object(),
            const std::string& session = "", double timeout_s = 30.0) {
    const long id = Send(method, params, session);
    const auto end = std::chrono::steady_clock::now() +
                     std::chrono::milliseconds(static_cast<long>(timeout_s * 1000));
    for (;;) {
      const Json m = Receive(end);
      if (m.contains("id") && m["id"] == id) {
        if (m.contains("error")) throw std::runtime_error(method + ": " + m["error"].dump());
        return m.value("result", Json::object());
      }
      events_.push_back(m);
    }
  }

  const std::vector<Json>& events() const { return events_; }

 private:
  long Send(const std::string& method, const Json& params, const std::string& session) {
    Json m = {{"id", ++next_id_}, {"method", method}, {"params", params}};
    if (!session.empty()) m["sessionId"] = session;
    std::string text = m.dump();
    text.push_back('\0');
    for (std::size_t done = 0; done < text.size();) {
      const ssize_t n = ::write(write_fd_, text.data() + done, text.size() - done);
      if (n <= 0) throw std::runtime_error("the browser closed its command pipe");
      done += static_cast<std::size_t>(n);
    }
    return next_id_;
  }

  Json Receive(std::chrono::steady_clock::time_point end) {
    for (;;) {
      const std::size_t nul = buffer_.find('\0');
      if (nul != std::string::npos) {
        const std::string text = buffer_.substr(0, nul);
        buffer_.erase(0, nul + 1);
        return Json::parse(text);
      }
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
          end - std::chrono::steady_clock::now());
      if (left.count() <= 0) throw std::runtime_error("no reply from the browser in time");
      pollfd p{read_fd_, POLLIN, 0};
      if (::poll(&p, 1, static_cast<int>(left.count())) <= 0) continue;
      char chunk[1 << 16];
      const ssize_t n = ::read(read_fd_, chunk, sizeof chunk);
      if (n <= 0) throw std::runtime_error("the browser closed its reply pipe");
      buffer_.append(chunk, static_cast<std::size_t>(n));
    }
  }

  pid_t pid_ = -1;
  int write_fd_ = -1, read_fd_ = -1;
  long next_id_ = 0;
  std::string buffer_;
  std::vector<Json> events_;
};

/// Standard base64 (the screenshot's encoding) to bytes.
inline std::string DecodeBase64(const std::string& s) {
  std::string out;
  int bits = 0, value = 0;
  for (char c : s) {
    int v;
    if (c >= 'A' && c <= 'Z')
      v = c - 'A';
    else if (c >= 'a' && c <= 'z')
      v = c - 'a' + 26;
    else if (c >= '0' && c <= '9')
      v = c - '0' + 52;
    else if (c == '+')
      v = 62;
    else if (c == '/')
      v = 63;
    else
      continue;  // '=' padding and line breaks
    value = (value << 6) | v;
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out.push_back(static_cast<char>((value >> bits) & 0xff));
    }
  }
  return out;
}

}  // namespace smctune::browser_test
