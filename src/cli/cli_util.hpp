// Small helpers shared by the subcommands.
#pragma once

#include <string>
#include <vector>

namespace ripples::cli {

std::string read_text_file(const std::string& path);

// Run the plotting script <script> (scripts/, or share/ripples/scripts of an installed ripples) with the
// Debian python (RIPPLES_PYTHON, RIPPLES_SCRIPTS_DIR override); a missing interpreter or a failing script is
// reported on stderr, never fatal: the data files are complete.
void run_plot_script(const std::string& script, const std::vector<std::string>& args, const std::string& who);

}  // namespace ripples::cli
