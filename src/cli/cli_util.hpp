// Small helpers shared by the subcommands.
#pragma once

#include <string>
#include <vector>

namespace ripples::cli {

std::string read_text_file(const std::string& path);

// Draw one figure of the Python package ripples_plot (python/, or share/ripples/python of an
// installed ripples) with the Debian python (RIPPLES_PYTHON, RIPPLES_PLOT_DIR override); a missing
// interpreter or a failing figure is reported on stderr, never fatal: the data files are complete.
void draw_figure(const std::string& figure, const std::vector<std::string>& args, const std::string& who);

}  // namespace ripples::cli
