// JSON text: the depth limit and parse errors that name the field (results/json_io.hpp).
#include <set>
#include <string>
#include <unordered_set>
#include <utility>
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

// Builds the document as nlohmann's DOM parser does, but appends each key of an object without
// looking it up (an ordered object's insertion searches its keys linearly, so an object of n
// keys cost n^2 / 2 string comparisons) and stops at the first key given twice in one object
// (found by a hash set per open object): linear in the size of the text.
class DomBuilder final : public nlohmann::json_sax<Json> {
 public:
  bool null() override { return Put(nullptr); }
  bool boolean(bool v) override { return Put(v); }
  bool number_integer(number_integer_t v) override { return Put(v); }
  bool number_unsigned(number_unsigned_t v) override { return Put(v); }
  bool number_float(number_float_t v, const string_t&) override { return Put(v); }
  bool string(string_t& v) override { return Put(std::move(v)); }
  bool binary(binary_t& v) override { return Put(Json::binary(std::move(v))); }
  bool start_object(std::size_t) override { return Open(Json::object()); }
  bool key(string_t& k) override {
    if (!keys_.back().insert(k).second) {
      duplicate_ = true;
      return false;
    }
    key_ = std::move(k);
    return true;
  }
  bool end_object() override { return Close(); }
  bool start_array(std::size_t) override { return Open(Json::array()); }
  bool end_array() override { return Close(); }
  bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception& e) override {
    error_ = e.what();
    return false;
  }
  Json Take() { return std::move(root_); }
  bool duplicate() const { return duplicate_; }
  const std::string& error() const { return error_; }

 private:
  // Adds v where the parser is (the root, the end of the open array, or under the last key of
  // the open object); returns its address. Elements of an open container do not move while a
  // child of it is open: only the innermost container grows.
  template <class V>
  Json* Add(V&& v) {
    if (open_.empty()) {
      root_ = Json(std::forward<V>(v));
      return &root_;
    }
    Json& top = *open_.back();
    if (top.is_array()) {
      auto& a = top.get_ref<Json::array_t&>();
      a.emplace_back(std::forward<V>(v));
      return &a.back();
    }
    auto& o = top.get_ref<Json::object_t&>();
    o.Container::emplace_back(std::move(key_), Json(std::forward<V>(v)));
    return &o.Container::back().second;
  }
  template <class V>
  bool Put(V&& v) {
    Add(std::forward<V>(v));
    return true;
  }
  bool Open(Json container) {
    open_.push_back(Add(std::move(container)));
    keys_.emplace_back();
    return true;
  }
  bool Close() {
    open_.pop_back();
    keys_.pop_back();
    return true;
  }
  Json root_;
  std::vector<Json*> open_;
  std::vector<std::unordered_set<std::string>> keys_;  // per open container (arrays: unused)
  std::string key_, error_;
  bool duplicate_ = false;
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
  DomBuilder builder;
  if (Json::sax_parse(text, &builder)) return builder.Take();  // strict: nothing may follow
  if (builder.duplicate()) {
    // A key given twice in one object would silently keep its last value.
    PathTracker keys(true);
    Json::sax_parse(text, &keys);
    Throw(what + ": duplicate key " + Excerpt(keys.duplicate()));
  }
  // Drop nlohmann's "[json.exception.parse_error.101] " prefix; name the field if the
  // document got that far (e.g. a number that overflows a double).
  std::string why = builder.error();
  if (!why.empty() && why.front() == '[') {
    if (auto close = why.find("] "); close != std::string::npos) why.erase(0, close + 2);
  }
  PathTracker tracker;
  Json::sax_parse(text, &tracker);
  const std::string at = Excerpt(tracker.Path());
  Throw(what + ": malformed JSON" + (at.empty() ? "" : " at " + at) + ": " + Excerpt(why, 200));
}

}  // namespace smctune
