#pragma once

#include <string>

namespace slung {

/// `text` with &, <, > and " escaped for HTML text and attribute values.
std::string HtmlEscape(const std::string& text);

/// RFC 4648 base64 (with '=' padding) of `bytes`, e.g. for a data: URI.
std::string Base64(const std::string& bytes);

/// The inline Markdown of the reports (**bold**, *italic*, `code`, [text](url)) as HTML, the
/// rest escaped.
std::string InlineMarkdownToHtml(const std::string& markdown);

/// Block Markdown as HTML, in the subset the reports' sections use: blank-line separated
/// paragraphs, "#"… headings (level capped at 6), "- " bullet lists and pipe tables (header
/// row, optional separator row, body rows), with inline Markdown inside each.
std::string MarkdownToHtml(const std::string& markdown);

}  // namespace slung
