#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

#include "core/math.hpp"
#include "results/json_detail.hpp"
#include "results/json_io.hpp"

// Files: reading JSON, --set assignments, output directories and atomic writes.
namespace smctune {
namespace {

using namespace json_detail;
namespace fs = std::filesystem;

std::string ErrnoText(int err) { return std::generic_category().message(err); }

// ---- --set helpers ---------------------------------------------------------------------------

/// Number (strtod over the whole text, so nan/inf too), else JSON, else the bare text.
Json ParseSetValue(const std::string& text, const std::string& assignment) {
  if (!text.empty()) {
    char* end = nullptr;
    const double d = std::strtod(text.c_str(), &end);
    if (end != text.c_str() && *end == '\0') {
      // Prefer nlohmann's reading when it accepts the text, so that integers stay integers
      // (noise.seed=7); it falls back to strtod for nan, inf, hex floats and overflow.
      try {
        Json parsed = Json::parse(text);
        if (parsed.is_number()) return parsed;
      } catch (const nlohmann::json::exception&) {
      }
      return Json(d);
    }
  }
  try {
    return Json::parse(text);
  } catch (const nlohmann::json::parse_error&) {
    return Json(text);
  } catch (const nlohmann::json::exception& e) {
    Throw("--set " + assignment + ": cannot read the value: " + e.what());
  }
}

std::vector<std::string> KeysOf(const Json& obj) {
  std::vector<std::string> keys;
  for (const auto& item : obj.items()) keys.push_back(item.key());
  return keys;
}

std::atomic<unsigned long> g_temp_counter{0};

std::string UniqueSuffix() {
  return std::to_string(::getpid()) + "." + std::to_string(g_temp_counter.fetch_add(1));
}

}  // namespace

// ---- files -----------------------------------------------------------------------------------

std::string ReadInputFile(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) Throw("cannot open " + path + ": " + ErrnoText(errno));
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    const int err = errno;
    ::close(fd);
    // Directories, FIFOs, devices (/dev/zero) and sockets: none is an input file.
    Throw("cannot read " + path + ": " +
          (S_ISDIR(st.st_mode) ? ErrnoText(EISDIR)
           : st.st_mode        ? std::string("not a regular file")
                               : ErrnoText(err)));
  }
  if (st.st_size > kMaxInputFileBytes) {
    ::close(fd);
    Throw("cannot read " + path + ": " + std::to_string(st.st_size) + " bytes exceeds the " +
          std::to_string(kMaxInputFileBytes) + "-byte limit of an input file");
  }
  std::string text;
  char buf[65536];
  for (;;) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n > 0) {
      text.append(buf, static_cast<std::size_t>(n));
      if (static_cast<long long>(text.size()) > kMaxInputFileBytes) {
        ::close(fd);
        Throw("cannot read " + path + ": it grew past the " + std::to_string(kMaxInputFileBytes) +
              "-byte limit of an input file");
      }
    } else if (n == 0) {
      break;
    } else if (errno != EINTR) {
      const int err = errno;
      ::close(fd);
      Throw("cannot read " + path + ": " + ErrnoText(err));
    }
  }
  ::close(fd);
  return text;
}

std::string ResolveAgainst(const std::string& dir, const std::string& path) {
  const fs::path p(path);
  if (dir.empty() || p.is_absolute()) return path;
  return (fs::path(dir) / p).string();
}

Json ReadJsonFile(const std::string& path) { return ParseJsonText(ReadInputFile(path), path); }

void ApplySetOverride(Json& j, const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos)
    Throw("--set \"" + assignment + "\": expected PATH=VALUE (e.g. gains.k3=50)");
  const std::string path = assignment.substr(0, eq);
  const std::string text = assignment.substr(eq + 1);
  if (path.empty()) Throw("--set \"" + assignment + "\": the path before '=' is empty");

  std::vector<std::string> parts;
  for (std::size_t start = 0;;) {
    const auto dot = path.find('.', start);
    parts.push_back(path.substr(start, dot == std::string::npos ? std::string::npos : dot - start));
    if (dot == std::string::npos) break;
    start = dot + 1;
  }

  Json* cur = &j;
  std::string walked;  // the path so far, for messages
  for (const std::string& part : parts) {
    const std::string where = walked.empty() ? "the top level" : walked;
    if (part.empty()) Throw("--set " + path + ": empty path component");
    if (cur->is_object()) {
      auto it = cur->find(part);
      if (it == cur->end())
        Throw("--set " + path + ": no key " + part + " in " + where +
              " (valid: " + Join(KeysOf(*cur)) + ")");
      cur = &*it;
    } else if (cur->is_array()) {
      const bool digits = std::all_of(part.begin(), part.end(),
                                      [](unsigned char ch) { return std::isdigit(ch) != 0; });
      const std::size_t size = cur->size();
      if (!digits || part.size() > 18 || std::stoull(part) >= size)
        Throw("--set " + path + ": " + part + " is not an index of " + where + " (size " +
              std::to_string(size) + ")");
      cur = &(*cur)[static_cast<std::size_t>(std::stoull(part))];
    } else {
      Throw("--set " + path + ": " + where + " is a " + cur->type_name() + ", it has no key " +
            part);
    }
    walked = Child(walked, part);
  }

  if (cur->is_string()) {
    // A string field takes the text as it is (observer.model=true is "true", not a boolean),
    // unless the text is itself a JSON string literal.
    try {
      Json parsed = Json::parse(text);
      *cur = parsed.is_string() ? parsed : Json(text);
    } catch (const nlohmann::json::exception&) {
      *cur = text;
    }
    return;
  }
  *cur = ParseSetValue(text, assignment);
}

void EnsureOutputDir(const std::string& dir) {
  auto fail = [&](const std::string& why) {
    Throw("cannot write to output directory " + dir + ": " + why);
  };
  if (dir.empty()) fail("the path is empty");
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) fail(ec.message());
  if (!fs::is_directory(dir, ec)) fail(ec ? ec.message() : "it is not a directory");

  const std::string probe = (fs::path(dir) / (".smctune-write-probe." + UniqueSuffix())).string();
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
  if (fd < 0) fail(ErrnoText(errno));
  const char byte = '\n';
  const bool wrote = ::write(fd, &byte, 1) == 1;
  const int write_err = errno;
  const bool closed = ::close(fd) == 0;
  const int close_err = errno;
  const bool removed = ::unlink(probe.c_str()) == 0;
  const int unlink_err = errno;
  if (!wrote) fail(ErrnoText(write_err));
  if (!closed) fail(ErrnoText(close_err));
  if (!removed) fail("cannot remove the probe file " + probe + ": " + ErrnoText(unlink_err));
}

void WriteFileAtomic(const std::string& path, const std::string& content) {
  if (path.empty()) Throw("cannot write file: the path is empty");
  // The counter keeps concurrent writers of one path in this process on separate temp files.
  const std::string tmp = path + ".tmp." + UniqueSuffix();
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0)
    Throw("cannot write " + path + ": cannot create temporary file " + tmp + ": " +
          ErrnoText(errno));
  auto fail = [&](const std::string& what, int err) {
    ::unlink(tmp.c_str());
    Throw("cannot write " + path + ": " + what + ": " + ErrnoText(err));
  };
  const char* data = content.data();
  std::size_t left = content.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, data, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int err = errno;
      ::close(fd);
      fail("writing " + tmp + " failed", err);
    }
    data += n;
    left -= static_cast<std::size_t>(n);
  }
  if (::close(fd) != 0) fail("closing " + tmp + " failed", errno);
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    ::unlink(tmp.c_str());
    Throw("cannot write " + path + ": renaming " + tmp + " failed: " + ec.message());
  }
}

}  // namespace smctune
