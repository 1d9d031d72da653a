#include "cli_util.hpp"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>

namespace ripples::cli {

std::string read_text_file(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

void run_plot_script(const std::string& script, const std::vector<std::string>& args, const std::string& who) {
    const char* env_scripts = std::getenv("RIPPLES_SCRIPTS_DIR");
    const char* env_python = std::getenv("RIPPLES_PYTHON");
    const std::string path = std::string(env_scripts ? env_scripts : RIPPLES_SCRIPTS_DIR) + "/" + script;
    const std::string python = env_python ? env_python : "/usr/bin/python3";
    if (!std::filesystem::exists(path) || !std::filesystem::exists(python)) {
        std::cerr << who << ": no PNG (" << python << " or " << path << " not found; set RIPPLES_PYTHON / RIPPLES_SCRIPTS_DIR)\n";
        return;
    }
    std::string cmd = "'" + python + "' '" + path + "'";
    for (const auto& a : args) cmd += " '" + a + "'";
    if (std::system(cmd.c_str()) != 0) std::cerr << who << ": the plotting script failed; the data files are complete\n";
}

}  // namespace ripples::cli
