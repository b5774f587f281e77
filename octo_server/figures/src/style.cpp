#include "octo_server/figures/style.hpp"

#include <algorithm>
#include <cstdio>
#include <locale>
#include <sstream>

#include "octo_server/figures/gnuplot.hpp"

namespace omni {

double FigureLayout::px_of_x(double x) const {
  return margin_left_px + (x - x_min) / (x_max - x_min) * plot_width_px();
}

double FigureLayout::py_of_y(double y) const {
  return height_px - margin_bottom_px - (y - y_min) / (y_max - y_min) * plot_height_px();
}

double FigureLayout::x_of_px(double px) const {
  return x_min + (px - margin_left_px) / plot_width_px() * (x_max - x_min);
}

double FigureLayout::y_of_py(double py) const {
  return y_min + (height_px - margin_bottom_px - py) / plot_height_px() * (y_max - y_min);
}

void FigureLayout::equalize_aspect() {
  const double m_per_px = std::max((x_max - x_min) / plot_width_px(), (y_max - y_min) / plot_height_px());
  const double cx = 0.5 * (x_min + x_max), cy = 0.5 * (y_min + y_max);
  const double hx = 0.5 * m_per_px * plot_width_px(), hy = 0.5 * m_per_px * plot_height_px();
  x_min = cx - hx;
  x_max = cx + hx;
  y_min = cy - hy;
  y_max = cy + hy;
}

std::string hex(const Rgb& c) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", c[0], c[1], c[2]);
  return buf;
}

std::string gnuplot_palette(const std::array<Rgb, 11>& colours) {
  std::string s = "set palette defined (";
  for (std::size_t i = 0; i < colours.size(); ++i) {
    if (i) s += ", ";
    s += std::to_string(i) + " '" + hex(colours[i]) + "'";
  }
  return s + ")\n";
}

std::string gnuplot_frame(const FigureLayout& l, const std::string& output_path, const std::string& title,
                          const std::string& x_label, const std::string& y_label, const std::string& cb_label) {
  std::ostringstream s;
  s.imbue(std::locale::classic());
  s.precision(12);
  s << "set terminal pngcairo size " << l.width_px << "," << l.height_px
    << " noenhanced font 'DejaVu Sans,11' background '#ffffff'\n"
    << "set output " << gnuplot_quote(output_path) << "\n"
    << "set lmargin at screen " << l.left() << "\nset rmargin at screen " << l.right() << "\n"
    << "set bmargin at screen " << l.bottom() << "\nset tmargin at screen " << l.top() << "\n"
    << "set xrange [" << l.x_min << ":" << l.x_max << "] noextend\n"
    << "set yrange [" << l.y_min << ":" << l.y_max << "] noextend\n"
    << "set title " << gnuplot_quote(title) << "\n"
    << "set xlabel " << gnuplot_quote(x_label) << "\nset ylabel " << gnuplot_quote(y_label) << "\n"
    << "set cblabel " << gnuplot_quote(cb_label) << "\n"
    << "set colorbox user origin screen " << l.right() + 30.0 / l.width_px << ", screen " << l.bottom()
    << " size screen " << 20.0 / l.width_px << ", screen " << l.top() - l.bottom() << "\n"
    << "set tics out nomirror\nset mxtics\nset mytics\nset border lw 1\nset key off\n";
  return s.str();
}

std::string gnuplot_background(const Rgb& colour) {
  return "set object 1 rectangle from graph 0, graph 0 to graph 1, graph 1 behind fillcolor rgb '" + hex(colour) +
         "' fillstyle solid 1.0 noborder\n";
}

}  // namespace omni
