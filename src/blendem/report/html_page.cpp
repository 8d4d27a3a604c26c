#include "blendem/report/html_page.hpp"

#include <fstream>
#include <sstream>
#include <stdexcept>

namespace blendem {

std::string html_escape(const std::string& text) {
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

std::string base64(const std::string& bytes) {
  static const char* kTable = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = (static_cast<unsigned char>(bytes[i]) << 16) | (static_cast<unsigned char>(bytes[i + 1]) << 8) |
                       static_cast<unsigned char>(bytes[i + 2]);
    out += kTable[v >> 18];
    out += kTable[(v >> 12) & 63];
    out += kTable[(v >> 6) & 63];
    out += kTable[v & 63];
  }
  if (i < bytes.size()) {
    unsigned v = static_cast<unsigned char>(bytes[i]) << 16;
    if (i + 1 < bytes.size()) v |= static_cast<unsigned char>(bytes[i + 1]) << 8;
    out += kTable[v >> 18];
    out += kTable[(v >> 12) & 63];
    out += i + 1 < bytes.size() ? kTable[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

HtmlPage::HtmlPage(std::string title) : title_(std::move(title)) {}

void HtmlPage::heading(const std::string& text, int level) {
  const std::string tag = 'h' + std::to_string(level);
  body_ += "<" + tag + ">" + html_escape(text) + "</" + tag + ">\n";
}

void HtmlPage::paragraph(const std::string& html) { body_ += "<p>" + html + "</p>\n"; }

void HtmlPage::preformatted(const std::string& text) { body_ += "<pre>" + html_escape(text) + "</pre>\n"; }

void HtmlPage::table(const std::vector<std::string>& header, const std::vector<std::vector<std::string>>& rows) {
  body_ += "<table>\n<tr>";
  for (const std::string& h : header) body_ += "<th>" + html_escape(h) + "</th>";
  body_ += "</tr>\n";
  for (const auto& row : rows) {
    body_ += "<tr>";
    for (const std::string& cell : row) body_ += "<td>" + html_escape(cell) + "</td>";
    body_ += "</tr>\n";
  }
  body_ += "</table>\n";
}

void HtmlPage::figure(const std::string& png_path, const std::string& caption, const std::string& svg_name) {
  std::ifstream in(png_path, std::ios::binary);
  if (!in) throw std::runtime_error(png_path + ": the figure is missing");
  std::stringstream bytes;
  bytes << in.rdbuf();
  body_ += "<figure><img alt=\"" + html_escape(caption) + "\" src=\"data:image/png;base64," + base64(bytes.str()) +
           "\"><figcaption>" + html_escape(caption);
  if (!svg_name.empty()) body_ += " <span class=\"file\">(vector: " + html_escape(svg_name) + ")</span>";
  body_ += "</figcaption></figure>\n";
}

std::string HtmlPage::finish() const {
  return "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>" + html_escape(title_) +
         "</title>\n<style>\n"
         "body{font-family:sans-serif;max-width:1600px;margin:1em auto;padding:0 1em;color:#222}\n"
         "table{border-collapse:collapse;margin:0.5em 0 1em}\n"
         "td,th{border:1px solid #bbb;padding:2px 8px;text-align:right}\n"
         "th{background:#eee}\n"
         "figure{margin:1em 0}\nimg{max-width:100%;height:auto;border:1px solid #ddd}\n"
         "figcaption{font-size:90%;color:#444}\n.file{color:#888}\n"
         "pre{background:#f6f6f6;padding:0.5em;overflow-x:auto;font-size:85%}\n"
         "</style>\n</head>\n<body>\n<h1>" +
         html_escape(title_) + "</h1>\n" + body_ +
         "<script>\n"
         "window.addEventListener('load', function () {\n"
         "  var images = Array.prototype.slice.call(document.images);\n"
         "  var broken = images.filter(function (i) { return !(i.complete && i.naturalWidth > 0); });\n"
         "  document.body.setAttribute('data-figures', String(images.length));\n"
         "  document.body.setAttribute('data-broken-figures', String(broken.length));\n"
         "  if (broken.length) console.error('broken figures: ' + broken.map(function (i) { return i.alt; }).join(', "
         "'));\n"
         "});\n"
         "</script>\n</body>\n</html>\n";
}

}  // namespace blendem
