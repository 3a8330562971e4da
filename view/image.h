// RGB images as the renderer reads them back, PNG files, and contact sheets.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace puppetry::view {

struct Image {
  int width = 0, height = 0;
  std::vector<uint8_t> rgb;  // [(row * width + column) * 3], the top row first
  const uint8_t* at(int column, int row) const { return &rgb[(static_cast<size_t>(row) * width + column) * 3]; }
};

std::string png_bytes(const Image& image);                    // a PNG file's contents
void write_png(const std::string& path, const Image& image);  // through a temp file and rename
Image read_png(const std::string& path);                      // throws motion::Error naming the file

// Images of one size in rows of `columns`, a 2-pixel white gap between them.
Image contact_sheet(const std::vector<Image>& tiles, int columns);

}  // namespace puppetry::view
