#include "study/data/json_lines.h"

#include <algorithm>
#include <iterator>
#include <optional>

#include "volume/base/format.h"

namespace dc::study {
namespace {

// A char iterator that publishes how far the parser has read.
class CountingIterator {
 public:
  using iterator_category = std::input_iterator_tag;
  using value_type = char;
  using difference_type = std::ptrdiff_t;
  using pointer = const char*;
  using reference = const char&;

  CountingIterator(const char* p, const char** latest) : p_(p), latest_(latest) {}
  reference operator*() const { return *p_; }
  CountingIterator& operator++() {
    ++p_;
    if (latest_ && p_ > *latest_) *latest_ = p_;
    return *this;
  }
  CountingIterator operator++(int) {
    auto old = *this;
    ++*this;
    return old;
  }
  bool operator==(const CountingIterator& o) const { return p_ == o.p_; }
  bool operator!=(const CountingIterator& o) const { return p_ != o.p_; }

 private:
  const char* p_;
  const char** latest_;
};

class LineRecorder : public nlohmann::json_sax<nlohmann::json> {
 public:
  LineRecorder(std::string_view text, const char** latest, JsonLines& lines)
      : begin_(text.data()), latest_(latest), lines_(lines) {
    for (std::size_t i = 0; i < text.size(); ++i) {
      if (text[i] == '\n') newlines_.push_back(i);
    }
  }

  bool null() override { return value(); }
  bool boolean(bool) override { return value(); }
  bool number_integer(number_integer_t) override { return value(); }
  bool number_unsigned(number_unsigned_t) override { return value(); }
  bool number_float(number_float_t, const string_t&) override { return value(); }
  bool string(string_t&) override { return value(); }
  bool binary(binary_t&) override { return value(); }
  bool start_object(std::size_t) override { return open(true); }
  bool end_object() override { return close(); }
  bool start_array(std::size_t) override { return open(false); }
  bool end_array() override { return close(); }
  bool key(string_t& k) override {
    stack_.back().key = k;
    lines_.set(childPointer(stack_.back().pointer, k), currentLine());
    return true;
  }
  bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception&) override {
    return false;
  }

 private:
  struct Frame {
    std::string pointer;
    bool object;
    std::string key;
    std::size_t index = 0;
  };

  // The line of the character just read (the lexer has consumed the token's last byte).
  int currentLine() const {
    const std::size_t offset = static_cast<std::size_t>(*latest_ - begin_);
    const std::size_t at = offset > 0 ? offset - 1 : 0;
    return 1 + static_cast<int>(std::lower_bound(newlines_.begin(), newlines_.end(), at) -
                                newlines_.begin());
  }
  std::string here() {
    if (stack_.empty()) return "";
    Frame& f = stack_.back();
    if (f.object) return childPointer(f.pointer, f.key);
    return childPointer(f.pointer, f.index++);
  }
  bool value() {
    const std::string p = here();
    if (!stack_.empty() && !stack_.back().object) lines_.set(p, currentLine());
    if (stack_.empty()) lines_.set(p, currentLine());
    return true;
  }
  bool open(bool object) {
    const std::string p = here();
    if (stack_.empty() || !stack_.back().object) lines_.set(p, currentLine());
    stack_.push_back(Frame{p, object, {}, 0});
    return true;
  }
  bool close() {
    stack_.pop_back();
    return true;
  }

  const char* begin_;
  const char** latest_;
  JsonLines& lines_;
  std::vector<std::size_t> newlines_;
  std::vector<Frame> stack_;
};

int lineOfOffset(std::string_view text, std::size_t offset) {
  offset = std::min(offset, text.size());
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + offset, '\n'));
}

// The byte offset where the nesting of arrays and objects first exceeds maxDepth (strings
// skipped), if it does: checked before parsing, whose line bookkeeping grows with the depth.
std::optional<std::size_t> tooDeep(std::string_view text, int maxDepth) {
  int depth = 0;
  bool inString = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (inString) {
      if (c == '\\')
        ++i;
      else if (c == '"')
        inString = false;
    } else if (c == '"') {
      inString = true;
    } else if (c == '[' || c == '{') {
      if (++depth > maxDepth) return i;
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
  return std::nullopt;
}

}  // namespace

int JsonLines::lineOf(const std::string& pointer) const {
  std::string p = pointer;
  for (;;) {
    if (auto it = lines_.find(p); it != lines_.end()) return it->second;
    if (p.empty()) return 1;
    p.erase(p.rfind('/'));
  }
}

std::string childPointer(const std::string& parent, std::string_view key) {
  std::string out = parent + "/";
  for (char c : key) {
    if (c == '~')
      out += "~0";
    else if (c == '/')
      out += "~1";
    else
      out += c;
  }
  return out;
}

std::string childPointer(const std::string& parent, std::size_t index) {
  return parent + "/" + std::to_string(index);
}

Result<ParsedJson> parseJsonWithLines(std::string_view text, const std::string& file) {
  ParsedJson out;
  if (auto at = tooDeep(text, kMaxJsonDepth)) {
    return badInput(file, strf("arrays and objects nested deeper than %d levels", kMaxJsonDepth),
                    lineOfOffset(text, *at));
  }
  try {
    out.value = nlohmann::json::parse(text.begin(), text.end());
  } catch (const nlohmann::json::parse_error& e) {
    // Keep nlohmann's sentence but put the position in our "file:line:" form.
    std::string what = e.what();
    if (auto c = what.find("column "); c != std::string::npos) {
      if (auto colon = what.find(": ", c); colon != std::string::npos)
        what = what.substr(colon + 2);
    }
    const std::size_t byte = e.byte > 0 ? e.byte - 1 : 0;
    return badInput(file, "not valid JSON: " + what, lineOfOffset(text, byte));
  } catch (const nlohmann::json::out_of_range& e) {
    // A number past the double range (1e400): nlohmann names the token, not where it is.
    std::string what = e.what();
    if (auto b = what.find("] "); b != std::string::npos) what = what.substr(b + 2);
    int line = 0;
    if (auto q = what.find('\''); q != std::string::npos) {
      const std::string token = what.substr(q + 1, what.rfind('\'') - q - 1);
      if (auto at = text.find(token); !token.empty() && at != std::string_view::npos)
        line = lineOfOffset(text, at);
    }
    return badInput(file, "not valid JSON: " + what + " (beyond the range of a double)", line);
  }
  const char* latest = text.data();
  LineRecorder rec(text, &latest, out.lines);
  CountingIterator first(text.data(), &latest), last(text.data() + text.size(), nullptr);
  nlohmann::json::sax_parse(first, last, &rec);
  return out;
}

}  // namespace dc::study
