#include "cli_util.hpp"
#include "commands.hpp"

#include <spawn.h>
#include <unistd.h>
#include <sys/wait.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>

namespace ripples::cli {

std::string read_text_file(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// The folder that holds the Python package ripples_plot: RIPPLES_PLOT_DIR, else
// ../share/ripples/python beside the running binary (an installed ripples), else the source tree
// it was built from.
std::string plot_package_directory() {
    if (const char* env = std::getenv("RIPPLES_PLOT_DIR")) return env;
    std::error_code ec;
    const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
    if (!ec) {
        const std::filesystem::path installed =
            exe.parent_path().parent_path() / "share" / "ripples" / "python";
        if (std::filesystem::is_directory(installed / "ripples_plot", ec)) return installed.string();
    }
    return RIPPLES_PLOT_DIR;
}

void draw_figure(const std::string& figure, const std::vector<std::string>& args, const std::string& who) {
    const char* env_python = std::getenv("RIPPLES_PYTHON");
    const std::string package = plot_package_directory();
    const std::string python = env_python ? env_python : "/usr/bin/python3";
    if (!std::filesystem::exists(package + "/ripples_plot/__main__.py") || !std::filesystem::exists(python)) {
        std::cerr << who << ": no PNG (" << python << " or " << package
                  << "/ripples_plot not found; set RIPPLES_PYTHON / RIPPLES_PLOT_DIR)\n";
        return;
    }
    // `python3 -m ripples_plot FIGURE ARGS` with the package's folder first on sys.path, as an
    // argument vector, no shell: paths given by the user are never parsed as commands.
    std::vector<std::string> words{
        python, "-c",
        "import runpy, sys; sys.path.insert(0, sys.argv.pop(1)); "
        "runpy.run_module('ripples_plot', run_name='__main__', alter_sys=True)",
        package, figure};
    words.insert(words.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (std::string& w : words) argv.push_back(w.data());
    argv.push_back(nullptr);
    pid_t pid = 0;
    const int failed = posix_spawn(&pid, python.c_str(), nullptr, nullptr, argv.data(), environ);
    int status = 0;
    if (failed != 0) {
        std::cerr << who << ": could not start " << python << ": " << std::strerror(failed)
                  << "; the data files are complete\n";
        return;
    }
    while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {}
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
        std::cerr << who << ": drawing the figure failed; the data files are complete\n";
}

CLI::Option* add_seed_option(CLI::App* app, std::uint64_t& seed, const std::string& help) {
    const CLI::Validator whole_seed(
        [](std::string& text) -> std::string {
            const bool digits = !text.empty() && text.size() <= 19 &&
                                text.find_first_not_of("0123456789") == std::string::npos;
            if (digits && (text.size() < 19 || text <= "9223372036854775807")) return "";
            return "seed " + text + ": must be a whole number in [0, 9223372036854775807]";
        },
        "UINT < 2^63");
    return app->add_option("--seed", seed, help)->check(whole_seed)->capture_default_str();
}

}  // namespace ripples::cli
