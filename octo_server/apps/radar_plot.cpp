// radar_plot: redraws the figures of a finished run from its saved figure data.
//   radar_plot PREFIX [--out OUT_PREFIX] [--only energy,doppler,doa,map]
// Reads PREFIX_figdata.cbor (octo_server --figures writes it) and writes PREFIX_energy.png,
// _doppler.png, _doa.png and _map.png (or under OUT_PREFIX).
// Exit status: 0 done, 2 bad usage, unreadable figure data or no gnuplot, 1 drawing failed.

#include <cstdio>
#include <string>
#include <vector>

#include "octo_server/figures/data.hpp"
#include "octo_server/figures/gnuplot.hpp"
#include "octo_server/figures/plots.hpp"
#include "program.hpp"

namespace {

// Figure kinds named in `names` (all when empty); returns false (with a message) on an unknown name.
bool select_figures(const std::vector<std::string>& names, std::vector<omni::FigureKind>& out) {
  if (names.empty()) {
    out.assign(std::begin(omni::kAllFigures), std::end(omni::kAllFigures));
    return true;
  }
  for (const std::string& n : names) {
    bool known = false;
    for (omni::FigureKind k : omni::kAllFigures) {
      if (n == omni::figure_name(k)) {
        out.push_back(k);
        known = true;
      }
    }
    if (!known) {
      std::fprintf(stderr, "radar_plot: --only: unknown figure '%s' (energy, doppler, doa, map)\n", n.c_str());
      return false;
    }
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"radar_plot: redraws a run's figures (energy, Doppler, DOA, map) from PREFIX_figdata.cbor"};
  std::string prefix, out_prefix;
  std::vector<std::string> only;
  app.add_option("prefix", prefix, "output prefix of an octo_server --figures run")->required();
  app.add_option("--out", out_prefix, "write the PNGs under this prefix instead");
  app.add_option("--only", only, "draw only these figures")->delimiter(',')->type_name("NAME,...");
  omni::app::add_version_flag(app, "radar_plot");
  app.footer("Exit status: 0 done, 2 bad usage, unreadable figure data or no gnuplot, 1 drawing failed.");
  if (const auto rc = omni::app::parse(app, argc, argv)) return *rc;
  std::vector<omni::FigureKind> kinds;
  if (!select_figures(only, kinds)) return 2;
  if (out_prefix.empty()) out_prefix = prefix;

  omni::FigureData data;
  std::filesystem::path gnuplot;
  try {
    data = omni::load_figure_data(omni::figure_data_path(prefix));
    gnuplot = omni::find_gnuplot();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "radar_plot: %s\n", e.what());
    return 2;
  }
  try {
    for (omni::FigureKind kind : kinds) {
      const std::filesystem::path path = omni::figure_path(out_prefix, kind);
      omni::draw_figure(kind, data, path, gnuplot);
      std::fprintf(stderr, "radar_plot: wrote %s\n", path.c_str());
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "radar_plot: %s\n", e.what());
    return 1;
  }
  return 0;
}
