#pragma once

#include <string>
#include <vector>

namespace slung {

/// A PNG of a ReportSection, already written under the report directory.
struct ReportFigure {
  std::string path;     ///< relative to the report directory, e.g. "figures/design-gains.png"
  std::string caption;  ///< Markdown inline text
};

/// A section of a report made by code that knows nothing of the report around it (e.g. the
/// design comparison of reports/schedule_comparison.h): a level-2 heading `title`, then
/// `markdown`, then `figures` in order (embedded as base64 in the HTML; a missing file is
/// stated, not fatal). report.md gets `markdown` verbatim; report.html renders it with
/// MarkdownToHtml (reports/html.h).
struct ReportSection {
  std::string title;
  std::string markdown;
  std::vector<ReportFigure> figures;
};

/// Builds report.md and report.html from the same calls, so that the two cannot drift. The
/// HTML is one self-contained page (styles inline, figures embedded).
class ReportBuilder {
 public:
  /// Starts both documents with `title` as the level-1 heading.
  explicit ReportBuilder(const std::string& title);

  /// A heading of `level` (2: section) with inline Markdown `text`.
  void Heading(int level, const std::string& text);
  void Paragraph(const std::string& text);
  void Bullets(const std::vector<std::string>& items);
  /// A table whose first column is left-aligned and the others right-aligned; a cell "yes" or
  /// "no" is coloured in the HTML.
  void Table(const std::vector<std::string>& header,
             const std::vector<std::vector<std::string>>& rows);
  /// A figure: `relative` is the PNG's path beside report.md, `png` its bytes for the HTML.
  void Image(const std::string& relative, const std::string& png, const std::string& caption);
  /// Block Markdown: verbatim into report.md, through MarkdownToHtml into report.html.
  void Markdown(const std::string& body);
  /// A collapsed block of JSON `text` under `summary`.
  void Code(const std::string& summary, const std::string& text);
  /// `section` (see ReportSection), its figures read from under `directory`.
  void Section(const ReportSection& section, const std::string& directory);

  std::string markdown() const { return md_; }
  std::string html() const { return html_ + "</body>\n</html>\n"; }

 private:
  std::string md_;
  std::string html_;
};

}  // namespace slung
