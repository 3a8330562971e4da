// A small SVG writer for plots and figures: shapes in pixel coordinates, text escaped.
#pragma once
#include <string>
#include <utility>
#include <vector>

namespace puppetry::metrics {

class Svg {
 public:
  Svg(double width_px, double height_px);
  void line(double x1, double y1, double x2, double y2, const std::string& stroke, double width = 1);
  void polyline(const std::vector<std::pair<double, double>>& points, const std::string& stroke, double width = 1);
  void rect(double x, double y, double w, double h, const std::string& fill, double opacity = 1);
  void circle(double x, double y, double r, const std::string& fill);
  void ring(double x, double y, double r, const std::string& stroke, double width = 1);
  // anchor: "start", "middle" or "end".
  void text(double x, double y, const std::string& text, double size_px = 11, const std::string& anchor = "start",
            const std::string& fill = "#222");
  std::string str() const;  // the whole document

 private:
  double width_, height_;
  std::string body_;
};

std::string svg_escape(const std::string& text);
// A PNG file's bytes as a data: URI, for an <img> inside a self-contained page.
std::string png_data_uri(const std::string& png);

}  // namespace puppetry::metrics
