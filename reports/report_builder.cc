#include "reports/report_builder.h"

#include <filesystem>

#include "common/atomic_file.h"
#include "reports/html.h"

namespace slung {

ReportBuilder::ReportBuilder(const std::string& title) {
  md_ += "# " + title + "\n\n";
  html_ += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>" +
           HtmlEscape(title) +
           "</title>\n<style>\n"
           "body{font-family:sans-serif;max-width:1100px;margin:2em auto;padding:0 1em;"
           "line-height:1.45;color:#222}\n"
           "table{border-collapse:collapse;margin:1em 0}th,td{border:1px solid #bbb;"
           "padding:3px 8px;text-align:right}th{background:#eee}td:first-child,th:first-child"
           "{text-align:left}\n"
           "code,pre{background:#f4f4f4}pre{padding:.6em;overflow-x:auto;font-size:85%}\n"
           "img{max-width:100%;border:1px solid #ddd}figure{margin:1.5em 0}"
           "figcaption{font-size:90%;color:#444}\n"
           ".yes{color:#060;font-weight:bold}.no{color:#a00;font-weight:bold}\n"
           "</style>\n</head>\n<body>\n<h1>" +
           HtmlEscape(title) + "</h1>\n";
}

void ReportBuilder::Heading(int level, const std::string& text) {
  md_ += std::string(level, '#') + " " + text + "\n\n";
  html_ += "<h" + std::to_string(level) + ">" + InlineMarkdownToHtml(text) + "</h" +
           std::to_string(level) + ">\n";
}

void ReportBuilder::Paragraph(const std::string& text) {
  md_ += text + "\n\n";
  html_ += "<p>" + InlineMarkdownToHtml(text) + "</p>\n";
}

void ReportBuilder::Bullets(const std::vector<std::string>& items) {
  html_ += "<ul>\n";
  for (const std::string& item : items) {
    md_ += "- " + item + "\n";
    html_ += "<li>" + InlineMarkdownToHtml(item) + "</li>\n";
  }
  md_ += "\n";
  html_ += "</ul>\n";
}

void ReportBuilder::Table(const std::vector<std::string>& header,
                          const std::vector<std::vector<std::string>>& rows) {
  md_ += "|";
  html_ += "<table>\n<tr>";
  for (const std::string& h : header) {
    md_ += " " + h + " |";
    html_ += "<th>" + InlineMarkdownToHtml(h) + "</th>";
  }
  md_ += "\n|";
  html_ += "</tr>\n";
  for (size_t i = 0; i < header.size(); ++i) md_ += i == 0 ? "---|" : "---:|";
  md_ += "\n";
  for (const auto& row : rows) {
    md_ += "|";
    html_ += "<tr>";
    for (const std::string& cell : row) {
      md_ += " " + cell + " |";
      std::string h = InlineMarkdownToHtml(cell);
      if (cell == "yes") h = "<span class=\"yes\">yes</span>";
      if (cell == "no") h = "<span class=\"no\">no</span>";
      html_ += "<td>" + h + "</td>";
    }
    md_ += "\n";
    html_ += "</tr>\n";
  }
  md_ += "\n";
  html_ += "</table>\n";
}

void ReportBuilder::Image(const std::string& relative, const std::string& png,
                          const std::string& caption) {
  md_ += "![" + caption + "](" + relative + ")\n\n*" + caption + "*\n\n";
  html_ += "<figure><img alt=\"" + HtmlEscape(caption) + "\" src=\"data:image/png;base64," +
           Base64(png) + "\"><figcaption>" + InlineMarkdownToHtml(caption) +
           "</figcaption></figure>\n";
}

void ReportBuilder::Markdown(const std::string& body) {
  const size_t end = body.find_last_not_of('\n');
  md_ += (end == std::string::npos ? "" : body.substr(0, end + 1)) + "\n\n";
  html_ += MarkdownToHtml(body);
}

void ReportBuilder::Code(const std::string& summary, const std::string& text) {
  md_ +=
      "<details><summary>" + summary + "</summary>\n\n```json\n" + text + "\n```\n\n</details>\n\n";
  html_ += "<details><summary>" + HtmlEscape(summary) + "</summary><pre>" + HtmlEscape(text) +
           "</pre></details>\n";
}

void ReportBuilder::Section(const ReportSection& section, const std::string& directory) {
  Heading(2, section.title);
  Markdown(section.markdown);
  for (const ReportFigure& figure : section.figures) {
    const std::string file = (std::filesystem::path(directory) / figure.path).string();
    if (std::filesystem::is_regular_file(file)) {
      Image(figure.path, ReadFile(file), figure.caption);
    } else {
      Paragraph("*Figure `" + figure.path + "` is missing:* " + figure.caption);
    }
  }
}

}  // namespace slung
