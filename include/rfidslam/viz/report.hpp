// HTML reports: a title and sections of paragraphs, tables and images referenced by relative
// path (the image files lie next to the HTML). A small inline script checks on load that every
// image loaded and writes "report ok N/N images" (or "report FAILED k/N images") into
// document.title, for people and for the headless-browser test.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace rfidslam::viz {

struct Paragraph {
  std::string text;
};

struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::string caption;
};

struct Image {
  std::string relative_path;  ///< relative to the HTML file, '/' separated
  std::string caption;
};

using Block = std::variant<Paragraph, Table, Image>;

struct Section {
  std::string heading;
  std::vector<Block> blocks;
};

struct Report {
  std::string title;
  std::vector<Section> sections;
};

/// Escapes & < > " ' for HTML text and attributes.
std::string html_escape(std::string_view text);

/// The whole self-contained HTML page (inline style and script, no external resources).
std::string report_html(const Report& report);

/// The images the report references, relative paths as given, in order.
std::vector<std::string> report_images(const Report& report);

/// Writes the report atomically. Throws IoError if a referenced image does not exist next to
/// it (write the images first) or if an image path is absolute or leaves the folder.
void write_report(const std::filesystem::path& html_path, const Report& report);

}  // namespace rfidslam::viz
