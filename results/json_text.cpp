// JSON text: the depth limit and parse errors that name the field (results/json_io.hpp).
#include <set>
#include <string>
#include <vector>

#include "core/excerpt.hpp"
#include "results/json_detail.hpp"
#include "results/json_io.hpp"

namespace smctune {

using json_detail::Throw;

namespace {

// Where a parse error happened, as a dotted path ("gains.k3"), for the message; with
// `duplicates`, also the first key given twice in one object (the parse stops there).
class PathTracker final : public nlohmann::json_sax<Json> {
 public:
  explicit PathTracker(bool duplicates = false) : duplicates_(duplicates) {}
  bool null() override { return Value(); }
  bool boolean(bool) override { return Value(); }
  bool number_integer(number_integer_t) override { return Value(); }
  bool number_unsigned(number_unsigned_t) override { return Value(); }
  bool number_float(number_float_t, const string_t&) override { return Value(); }
  bool string(string_t&) override { return Value(); }
  bool binary(binary_t&) override { return Value(); }
  bool start_object(std::size_t) override {
    Value();
    stack_.push_back({false, 0, ""});
    return true;
  }
  bool key(string_t& k) override {
    stack_.back().key = k;
    if (duplicates_ && !stack_.back().keys.insert(k).second) {
      duplicate_ = Path();
      return false;
    }
    return true;
  }
  /// The path of the first duplicate key ("" if none).
  const std::string& duplicate() const { return duplicate_; }
  bool end_object() override { return Pop(); }
  bool start_array(std::size_t) override {
    Value();
    stack_.push_back({true, 0, ""});
    return true;
  }
  bool end_array() override { return Pop(); }
  bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception&) override {
    return false;
  }
  /// The path of the value being read when the parser stopped ("" at the top level).
  std::string Path() const {
    std::string p;
    for (std::size_t i = 0; i < stack_.size(); ++i) {
      const Level& l = stack_[i];
      if (l.array) {
        // An enclosing array counted the element being read; the innermost one has not yet
        // counted the element that failed to parse.
        const std::size_t index = i + 1 < stack_.size() ? l.index - 1 : l.index;
        p += "[" + std::to_string(index) + "]";
      } else if (!l.key.empty()) {
        p += (p.empty() ? "" : ".") + l.key;
      }
    }
    return p;
  }

 private:
  struct Level {
    bool array;
    std::size_t index;
    std::string key;
    std::set<std::string> keys = {};  // an object's keys so far (with duplicates_)
  };
  bool Value() {
    if (!stack_.empty() && stack_.back().array) ++stack_.back().index;
    return true;
  }
  bool Pop() {
    stack_.pop_back();
    return true;
  }
  std::vector<Level> stack_;
  bool duplicates_;
  std::string duplicate_;
};

}  // namespace

void CheckJsonDepth(const std::string& text, const std::string& what) {
  int depth = 0;
  bool in_string = false, escaped = false;
  for (const char c : text) {
    if (in_string) {
      if (escaped)
        escaped = false;
      else if (c == '\\')
        escaped = true;
      else if (c == '"')
        in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > kMaxJsonDepth)
        Throw(what + ": JSON nested deeper than " + std::to_string(kMaxJsonDepth) + " levels");
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
}

Json ParseJsonText(const std::string& text, const std::string& what) {
  CheckJsonDepth(text, what);
  // nlohmann's lexer takes a NUL for the end of the input, so "{}\0garbage" would parse; JSON
  // text holds no NUL anywhere (in a string it must be written \u0000).
  if (const auto nul = text.find('\0'); nul != std::string::npos)
    Throw(what + ": a NUL byte at offset " + std::to_string(nul) + " (JSON text holds none)");
  Json j;
  try {
    j = Json::parse(text);  // strict: anything after the document is an error
  } catch (const nlohmann::json::exception& e) {
    // Drop nlohmann's "[json.exception.parse_error.101] " prefix; name the field if the
    // document got that far (e.g. a number that overflows a double).
    std::string why = e.what();
    if (!why.empty() && why.front() == '[') {
      if (auto close = why.find("] "); close != std::string::npos) why.erase(0, close + 2);
    }
    PathTracker tracker;
    Json::sax_parse(text, &tracker);
    const std::string at = Excerpt(tracker.Path());
    Throw(what + ": malformed JSON" + (at.empty() ? "" : " at " + at) + ": " + Excerpt(why, 200));
  }
  // A key given twice in one object would silently keep its last value.
  PathTracker keys(true);
  Json::sax_parse(text, &keys);
  if (!keys.duplicate().empty()) Throw(what + ": duplicate key " + Excerpt(keys.duplicate()));
  return j;
}

}  // namespace smctune
