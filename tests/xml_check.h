// A small well-formedness check for the SVG and HTML the writers produce:
// balanced tags, quoted attributes, entities only as &name; or &#n;.
#pragma once

#include <cctype>
#include <regex>
#include <set>
#include <string>
#include <vector>

namespace scan2bim::testing {

// Attributes between `at` and the tag's end `e`: name="value" pairs (no '<'
// in values), then an optional '/'. Not a regex: plan paths run to megabytes.
inline std::string AttributeProblem(const std::string& s, size_t at, size_t e) {
  auto space = [&] {
    while (at < e && std::isspace(static_cast<unsigned char>(s[at]))) ++at;
  };
  for (space(); at < e; space()) {
    if (s[at] == '/' && at + 1 == e) return "";
    const size_t name = at;
    while (at < e && (std::isalnum(static_cast<unsigned char>(s[at])) || s[at] == '-' ||
                      s[at] == ':' || s[at] == '_' || s[at] == '.'))
      ++at;
    if (at == name) return "bad attribute name";
    space();
    if (at >= e || s[at] != '=') return "attribute without a value";
    ++at;
    space();
    if (at >= e || s[at] != '"') return "unquoted attribute";
    const size_t close = s.find('"', at + 1);
    if (close == std::string::npos || close > e) return "unterminated attribute";
    if (s.find('<', at) < close) return "'<' in an attribute";
    at = close + 1;
  }
  return "";
}

// "" when well formed, else what is wrong and where. With html, void
// elements (meta, br, ...) need no end tag and script / style hold raw text.
inline std::string XmlProblem(const std::string& s, bool html = false) {
  static const std::set<std::string> kVoid = {"meta", "br", "hr", "img", "input", "link"};
  std::vector<std::string> open;
  size_t i = 0;
  auto where = [&](size_t at) { return " at byte " + std::to_string(at); };
  while (i < s.size()) {
    if (s[i] == '&') {
      static const std::regex kEntity("^&([a-zA-Z]+|#[0-9]+|#x[0-9a-fA-F]+);");
      if (!std::regex_search(s.begin() + i, s.begin() + std::min(s.size(), i + 12), kEntity))
        return "bare '&'" + where(i);
      ++i;
      continue;
    }
    if (s[i] != '<') {
      ++i;
      continue;
    }
    for (const char* skip : {"<?", "<!--", "<!"}) {
      if (s.compare(i, std::string(skip).size(), skip) != 0) continue;
      const char* end = skip[1] == '?' ? "?>" : skip[2] == '-' ? "-->" : ">";
      size_t e = s.find(end, i);
      if (e == std::string::npos) return std::string("unterminated ") + skip + where(i);
      i = e + std::string(end).size();
      goto next;
    }
    {
      const size_t e = s.find('>', i);
      if (e == std::string::npos) return "unterminated tag" + where(i);
      const bool closing = s[i + 1] == '/';
      const size_t name_at = i + (closing ? 2 : 1);
      size_t name_end = name_at;
      while (name_end < e && (std::isalnum(static_cast<unsigned char>(s[name_end])) ||
                              s[name_end] == '-' || s[name_end] == ':'))
        ++name_end;
      const std::string name = s.substr(name_at, name_end - name_at);
      if (name.empty()) return "tag without a name" + where(i);
      if (closing) {
        if (open.empty() || open.back() != name)
          return "</" + name + "> closes " + (open.empty() ? "nothing" : "<" + open.back() + ">") +
                 where(i);
        open.pop_back();
        i = e + 1;
        continue;
      }
      const std::string bad = AttributeProblem(s, name_end, e);
      if (!bad.empty()) return bad + " in <" + name + ">" + where(i);
      const bool self_closing = s[e - 1] == '/';
      i = e + 1;
      if (self_closing || (html && kVoid.count(name))) continue;
      if (html && (name == "script" || name == "style")) {
        const size_t end = s.find("</" + name + ">", i);
        if (end == std::string::npos) return "unterminated <" + name + ">" + where(i);
        i = end;
      }
      open.push_back(name);
    }
  next:;
  }
  if (!open.empty()) return "<" + open.back() + "> is never closed";
  return "";
}

}  // namespace scan2bim::testing
