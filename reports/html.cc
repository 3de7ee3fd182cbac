#include "reports/html.h"

#include <algorithm>
#include <regex>
#include <sstream>
#include <vector>

namespace slung {
namespace {

// The cells of a pipe-table row "| a | b |", trimmed.
std::vector<std::string> TableCells(const std::string& row) {
  std::vector<std::string> out;
  std::string s = row.substr(1);
  if (!s.empty() && s.back() == '|') s.pop_back();
  std::istringstream l(s);
  for (std::string cell; std::getline(l, cell, '|');) {
    const size_t a = cell.find_first_not_of(' '), b = cell.find_last_not_of(' ');
    out.push_back(a == std::string::npos ? "" : cell.substr(a, b - a + 1));
  }
  return out;
}

// Renders the pipe table starting at lines[*i] and advances *i past it.
std::string TableToHtml(const std::vector<std::string>& lines, size_t* i) {
  std::string html = "<table>\n<tr>";
  for (const std::string& c : TableCells(lines[*i])) {
    html += "<th>" + InlineMarkdownToHtml(c) + "</th>";
  }
  html += "</tr>\n";
  ++*i;
  if (*i < lines.size() && lines[*i].find_first_not_of("|:- ") == std::string::npos) ++*i;
  for (; *i < lines.size() && !lines[*i].empty() && lines[*i][0] == '|'; ++*i) {
    html += "<tr>";
    for (const std::string& c : TableCells(lines[*i])) {
      html += "<td>" + InlineMarkdownToHtml(c) + "</td>";
    }
    html += "</tr>\n";
  }
  return html + "</table>\n";
}

// Renders the bullet list starting at lines[*i] and advances *i past it.
std::string BulletsToHtml(const std::vector<std::string>& lines, size_t* i) {
  std::string html = "<ul>\n";
  for (; *i < lines.size() && lines[*i].rfind("- ", 0) == 0; ++*i) {
    html += "<li>" + InlineMarkdownToHtml(lines[*i].substr(2)) + "</li>\n";
  }
  return html + "</ul>\n";
}

std::string HeadingToHtml(const std::string& line) {
  const size_t level = line.find_first_not_of('#');
  const std::string text = level == std::string::npos ? "" : line.substr(level + 1);
  const std::string h = std::to_string(std::min<size_t>(level, 6));
  return "<h" + h + ">" + InlineMarkdownToHtml(text) + "</h" + h + ">\n";
}

}  // namespace

std::string HtmlEscape(const std::string& text) {
  std::string out;
  for (char c : text) {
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
      default:
        out += c;
    }
  }
  return out;
}

std::string Base64(const std::string& bytes) {
  static const char* table = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  const auto byte = [&](size_t i) {
    return static_cast<unsigned>(static_cast<unsigned char>(bytes[i]));
  };
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = (byte(i) << 16) | (byte(i + 1) << 8) | byte(i + 2);
    out += table[(v >> 18) & 63];
    out += table[(v >> 12) & 63];
    out += table[(v >> 6) & 63];
    out += table[v & 63];
  }
  if (i + 1 == bytes.size()) {
    const unsigned v = byte(i) << 16;
    out += table[(v >> 18) & 63];
    out += table[(v >> 12) & 63];
    out += "==";
  } else if (i + 2 == bytes.size()) {
    const unsigned v = (byte(i) << 16) | (byte(i + 1) << 8);
    out += table[(v >> 18) & 63];
    out += table[(v >> 12) & 63];
    out += table[(v >> 6) & 63];
    out += '=';
  }
  return out;
}

std::string InlineMarkdownToHtml(const std::string& markdown) {
  std::string s = HtmlEscape(markdown);
  s = std::regex_replace(s, std::regex("\\*\\*([^*]+)\\*\\*"), "<strong>$1</strong>");
  s = std::regex_replace(s, std::regex("\\*([^*]+)\\*"), "<em>$1</em>");
  s = std::regex_replace(s, std::regex("`([^`]+)`"), "<code>$1</code>");
  s = std::regex_replace(s, std::regex("\\[([^\\]]+)\\]\\(([^)]+)\\)"), "<a href=\"$2\">$1</a>");
  return s;
}

std::string MarkdownToHtml(const std::string& markdown) {
  std::vector<std::string> lines;
  std::istringstream in(markdown);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  std::string html, paragraph;
  const auto flush = [&]() {
    if (!paragraph.empty()) html += "<p>" + InlineMarkdownToHtml(paragraph) + "</p>\n";
    paragraph.clear();
  };
  for (size_t i = 0; i < lines.size();) {
    const std::string& line = lines[i];
    if (line.find_first_not_of(' ') == std::string::npos) {
      flush();
      ++i;
    } else if (line[0] == '#') {
      flush();
      html += HeadingToHtml(line);
      ++i;
    } else if (line.rfind("- ", 0) == 0) {
      flush();
      html += BulletsToHtml(lines, &i);
    } else if (line[0] == '|') {
      flush();
      html += TableToHtml(lines, &i);
    } else {
      paragraph += (paragraph.empty() ? "" : " ") + line;
      ++i;
    }
  }
  flush();
  return html;
}

}  // namespace slung
