// Whole-file reads and atomic writes: a file Puppetry writes appears whole or not at all.
#pragma once
#include <string>
#include <string_view>
#include <vector>

namespace puppetry::motion {

// Throws Error("path: cannot read: reason").
std::string read_file(const std::string& path);
// Writes `contents` to a temporary file beside `path`, flushes it, then renames it over `path`.
// Throws std::runtime_error on failure and leaves no partial file behind.
void write_file_atomic(const std::string& path, std::string_view contents);
// Text made safe inside XML (and SVG, HTML) content and attribute values: & < > " escaped.
std::string xml_escape(std::string_view text);

// BVH files of `inputs`: files as given, folders as their *.bvh sorted by name. Throws Error naming
// a folder that holds none.
std::vector<std::string> bvh_files(const std::vector<std::string>& inputs);

}  // namespace puppetry::motion
