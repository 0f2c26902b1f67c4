// Text of the report page (results/html_report.hpp): escaping, the 4-digit display rule and the
// Markdown subset the reports write.
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "core/math.hpp"
#include "results/html_report.hpp"

namespace smctune {

std::string HtmlEscape(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

const Json& Field(const Json& j, const std::string& key) {
  static const Json null;
  if (!j.is_object()) return null;
  const auto it = j.find(key);
  return it == j.end() ? null : *it;
}

std::string Sig4(double v) { return std::isfinite(v) ? FormatNumber("%.4g", v) : "n/a"; }

Json PlotValue(double v) {
  if (!std::isfinite(v)) return nullptr;
  return std::strtod(FormatNumber("%.6g", v).c_str(), nullptr);
}

namespace {

bool WordChar(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }

// Significant digits of a decimal token's mantissa ("0.004983" -> 4, "1.500e-03" -> 4).
int SignificantDigits(const std::string& tok) {
  int n = 0;
  bool leading = true;
  for (char c : tok) {
    if (c == 'e' || c == 'E') break;
    if (!std::isdigit(static_cast<unsigned char>(c))) continue;
    if (leading && c == '0') continue;
    leading = false;
    ++n;
  }
  return n;
}

}  // namespace

std::string RoundDigits(const std::string& text) {
  std::string out;
  std::size_t i = 0;
  bool code = false;
  while (i < text.size()) {
    const char c = text[i];
    if (c == '`') code = !code;
    const bool starts = !code && std::isdigit(static_cast<unsigned char>(c)) &&
                        (i == 0 || (!WordChar(text[i - 1]) && text[i - 1] != '.'));
    if (!starts) {
      out += c;
      ++i;
      continue;
    }
    // The longest decimal number here: digits, an optional fraction, an optional exponent.
    std::size_t j = i;
    while (j < text.size() && std::isdigit(static_cast<unsigned char>(text[j]))) ++j;
    bool decimal = false;
    if (j + 1 < text.size() && text[j] == '.' &&
        std::isdigit(static_cast<unsigned char>(text[j + 1]))) {
      decimal = true;
      ++j;
      while (j < text.size() && std::isdigit(static_cast<unsigned char>(text[j]))) ++j;
    }
    if (j + 1 < text.size() && (text[j] == 'e' || text[j] == 'E')) {
      std::size_t k = j + 1;
      if (k < text.size() && (text[k] == '+' || text[k] == '-')) ++k;
      if (k < text.size() && std::isdigit(static_cast<unsigned char>(text[k]))) {
        decimal = true;
        while (k < text.size() && std::isdigit(static_cast<unsigned char>(text[k]))) ++k;
        j = k;
      }
    }
    const std::string tok = text.substr(i, j - i);
    // Part of a word, a path or a version ("4.12345.json", "0.1.0", "12ab"): left as it is.
    const bool embedded =
        j < text.size() &&
        (WordChar(text[j]) || (text[j] == '.' && j + 1 < text.size() && WordChar(text[j + 1])));
    if (decimal && !embedded && SignificantDigits(tok) > 4)
      out += FormatNumber("%.4g", std::strtod(tok.c_str(), nullptr));
    else
      out += tok;
    i = j;
  }
  return out;
}

namespace {

// Inline Markdown of one line: `code`, **bold**, *emphasis*, [text](link) -> text,
// ![alt](src) -> nothing. Text is escaped; numbers rounded (RoundDigits) outside code.
std::string Inline(const std::string& s) {
  std::string out;
  bool bold = false, em = false;
  std::string run;  // plain text not yet emitted
  auto flush = [&] {
    out += HtmlEscape(RoundDigits(run));
    run.clear();
  };
  for (std::size_t i = 0; i < s.size(); ++i) {
    const char c = s[i];
    if (c == '\\' && i + 1 < s.size() && std::ispunct(static_cast<unsigned char>(s[i + 1]))) {
      run += s[++i];
    } else if (c == '`') {
      const std::size_t e = s.find('`', i + 1);
      if (e == std::string::npos) {
        run += c;
        continue;
      }
      flush();
      out += "<code>" + HtmlEscape(s.substr(i + 1, e - i - 1)) + "</code>";
      i = e;
    } else if (c == '*' && i + 1 < s.size() && s[i + 1] == '*') {
      flush();
      out += bold ? "</strong>" : "<strong>";
      bold = !bold;
      ++i;
    } else if (c == '*' &&
               (em ? i > 0 && s[i - 1] != ' '
                   : (i == 0 || !WordChar(s[i - 1])) && i + 1 < s.size() && WordChar(s[i + 1]))) {
      flush();
      out += em ? "</em>" : "<em>";
      em = !em;
    } else if ((c == '[' || (c == '!' && i + 1 < s.size() && s[i + 1] == '[')) &&
               s.find("](", i) != std::string::npos) {
      const bool image = c == '!';
      const std::size_t close = s.find("](", i);
      const std::size_t end = s.find(')', close);
      if (end == std::string::npos) {
        run += c;
        continue;
      }
      if (!image) run += s.substr(i + 1, close - i - 1);
      i = end;
    } else {
      run += c;
    }
  }
  flush();
  if (em) out += "</em>";
  if (bold) out += "</strong>";
  return out;
}

std::vector<std::string> Cells(const std::string& line) {
  std::vector<std::string> cells;
  std::string cur;
  for (std::size_t i = 1; i < line.size(); ++i) {  // past the leading '|'
    if (line[i] == '\\' && i + 1 < line.size() && line[i + 1] == '|') {
      cur += "\\|";
      ++i;
    } else if (line[i] == '|') {
      cells.push_back(cur);
      cur.clear();
    } else {
      cur += line[i];
    }
  }
  for (std::string& c : cells) {
    while (!c.empty() && c.front() == ' ') c.erase(c.begin());
    while (!c.empty() && c.back() == ' ') c.pop_back();
  }
  return cells;
}

bool Separator(const std::string& line) {
  return line.size() > 1 && line[0] == '|' && line.find_first_not_of("|-: ") == std::string::npos;
}

}  // namespace

std::string MarkdownToHtml(const std::string& md) {
  std::istringstream in(md);
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  std::string html, para;
  int list = 0;  // open list levels
  auto close_para = [&] {
    if (!para.empty()) html += "<p>" + Inline(para) + "</p>\n";
    para.clear();
  };
  auto close_lists = [&](int to) {
    for (; list > to; --list) html += "</li></ul>\n";
  };
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const std::string& l = lines[i];
    if (l.empty()) {
      close_para();
      close_lists(0);
      continue;
    }
    if (l[0] == '#') {
      close_para();
      close_lists(0);
      std::size_t level = l.find_first_not_of('#');
      if (level == std::string::npos) level = l.size();
      const std::string h = std::to_string(std::min<std::size_t>(level + 1, 6));
      html += "<h" + h + ">" + Inline(l.substr(std::min(l.size(), level + 1))) + "</h" + h + ">\n";
      continue;
    }
    if (l[0] == '|') {
      close_para();
      close_lists(0);
      bool th = i + 1 < lines.size() && Separator(lines[i + 1]);  // a header row
      html += "<table>\n";
      for (; i < lines.size() && !lines[i].empty() && lines[i][0] == '|'; ++i) {
        if (Separator(lines[i])) continue;
        html += "<tr>";
        for (const std::string& c : Cells(lines[i]))
          html += (th ? "<th>" : "<td>") + Inline(c) + (th ? "</th>" : "</td>");
        html += "</tr>\n";
        th = false;
      }
      --i;
      html += "</table>\n";
      continue;
    }
    const std::size_t indent = l.find_first_not_of(' ');
    if (indent != std::string::npos && l.compare(indent, 2, "- ") == 0) {
      close_para();
      const int level = indent >= 2 ? 2 : 1;
      if (level > list) {
        for (; list < level; ++list) html += "<ul><li>";
      } else {
        close_lists(level);
        html += "</li><li>";
      }
      html += Inline(l.substr(indent + 2));
      continue;
    }
    if (list > 0 && indent != std::string::npos && indent >= 2) {  // continuation of an item
      html += ' ';  // appended apart: GCC 12 warns falsely on " " + std::string (PR 105651)
      html += Inline(l.substr(indent));
      continue;
    }
    close_lists(0);
    para += (para.empty() ? "" : " ") + l;
  }
  close_para();
  close_lists(0);
  return html;
}

std::string MarkdownSection(const std::string& md, const std::string& title) {
  const std::string head = "## " + title + "\n";
  std::size_t b = md.rfind(head, 0) == 0 ? 0 : md.find("\n" + head);
  if (b == std::string::npos) return "";
  b = md.find('\n', b + (b == 0 ? 0 : 1)) + 1;
  std::size_t e = md.find("\n## ", b);
  return md.substr(b, e == std::string::npos ? std::string::npos : e + 1 - b);
}

}  // namespace smctune
