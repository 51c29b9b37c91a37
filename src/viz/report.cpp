#include "rfidslam/viz/report.hpp"

#include <sstream>

#include "rfidslam/core/errors.hpp"
#include "rfidslam/io/atomic_file.hpp"

namespace rfidslam::viz {
namespace {

constexpr const char* kStyle = R"(body{font-family:sans-serif;max-width:1100px;margin:2em auto;
padding:0 1em;color:#222}h1{font-size:1.6em}h2{font-size:1.25em;border-bottom:1px solid #ccc}
table{border-collapse:collapse;margin:.5em 0}td,th{border:1px solid #bbb;padding:.25em .6em;
text-align:left}th{background:#eee}figure{margin:1em 0}img{max-width:100%;border:1px solid #ddd}
figcaption{font-size:.9em;color:#555}#image-check{font-size:.8em;color:#777})";

// On load: count images that really decoded and write the result into the title.
constexpr const char* kScript = R"(window.addEventListener('load', function () {
  var images = document.images, ok = 0;
  for (var i = 0; i < images.length; ++i) {
    if (images[i].complete && images[i].naturalWidth > 0) ++ok;
  }
  var status = (ok === images.length ? 'report ok ' : 'report FAILED ') + ok + '/' +
      images.length + ' images';
  document.title = status + ' - ' + document.title;
  document.getElementById('image-check').textContent = status;
});)";

void write_block(std::ostringstream& out, const Paragraph& p) {
  out << "<p>" << html_escape(p.text) << "</p>\n";
}

void write_block(std::ostringstream& out, const Table& t) {
  out << "<table>\n";
  if (!t.caption.empty()) out << "<caption>" << html_escape(t.caption) << "</caption>\n";
  if (!t.header.empty()) {
    out << "<tr>";
    for (const std::string& h : t.header) out << "<th>" << html_escape(h) << "</th>";
    out << "</tr>\n";
  }
  for (const std::vector<std::string>& row : t.rows) {
    out << "<tr>";
    for (const std::string& cell : row) out << "<td>" << html_escape(cell) << "</td>";
    out << "</tr>\n";
  }
  out << "</table>\n";
}

void write_block(std::ostringstream& out, const Image& image) {
  out << "<figure><img src=\"" << html_escape(image.relative_path) << "\" alt=\""
      << html_escape(image.caption.empty() ? image.relative_path : image.caption) << "\">";
  if (!image.caption.empty())
    out << "<figcaption>" << html_escape(image.caption) << "</figcaption>";
  out << "</figure>\n";
}

void require_inside(const std::filesystem::path& html_path, const std::string& relative) {
  const std::filesystem::path rel(relative);
  bool leaves = rel.is_absolute() || rel.has_root_name() || relative.empty();
  for (const std::filesystem::path& part : rel) leaves = leaves || part == "..";
  if (leaves) {
    throw IoError(html_path.string(), 0, "image",
                  "'" + relative + "' must be a relative path inside the report's folder");
  }
  if (!std::filesystem::is_regular_file(html_path.parent_path() / rel)) {
    throw IoError(html_path.string(), 0, "image", "'" + relative + "' does not exist");
  }
}

}  // namespace

std::string html_escape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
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

std::string report_html(const Report& report) {
  std::ostringstream out;
  out << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>"
      << html_escape(report.title) << "</title>\n<style>" << kStyle << "</style>\n<script>"
      << kScript << "</script>\n</head>\n<body>\n<h1>" << html_escape(report.title) << "</h1>\n";
  for (const Section& section : report.sections) {
    out << "<section>\n<h2>" << html_escape(section.heading) << "</h2>\n";
    for (const Block& block : section.blocks) {
      std::visit([&out](const auto& b) { write_block(out, b); }, block);
    }
    out << "</section>\n";
  }
  out << "<p id=\"image-check\">images not checked (scripts disabled)</p>\n</body>\n</html>\n";
  return out.str();
}

std::vector<std::string> report_images(const Report& report) {
  std::vector<std::string> images;
  for (const Section& section : report.sections) {
    for (const Block& block : section.blocks) {
      if (const Image* image = std::get_if<Image>(&block)) images.push_back(image->relative_path);
    }
  }
  return images;
}

void write_report(const std::filesystem::path& html_path, const Report& report) {
  for (const std::string& image : report_images(report)) require_inside(html_path, image);
  io::write_file_atomic(html_path, report_html(report));
}

}  // namespace rfidslam::viz
