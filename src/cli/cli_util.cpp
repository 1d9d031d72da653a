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

// Where the plotting scripts are: RIPPLES_SCRIPTS_DIR, else ../share/ripples/scripts beside the
// running binary (an installed ripples), else the source tree it was built from.
std::string scripts_directory() {
    if (const char* env = std::getenv("RIPPLES_SCRIPTS_DIR")) return env;
    std::error_code ec;
    const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
    if (!ec) {
        const std::filesystem::path installed =
            exe.parent_path().parent_path() / "share" / "ripples" / "scripts";
        if (std::filesystem::is_directory(installed, ec)) return installed.string();
    }
    return RIPPLES_SCRIPTS_DIR;
}

void run_plot_script(const std::string& script, const std::vector<std::string>& args,
                     const std::string& who) {
    const char* env_python = std::getenv("RIPPLES_PYTHON");
    const std::string path = scripts_directory() + "/" + script;
    const std::string python = env_python ? env_python : "/usr/bin/python3";
    if (!std::filesystem::exists(path) || !std::filesystem::exists(python)) {
        std::cerr << who << ": no PNG (" << python << " or " << path
                  << " not found; set RIPPLES_PYTHON / RIPPLES_SCRIPTS_DIR)\n";
        return;
    }
    // An argument vector, no shell: paths given by the user are never parsed as commands.
    std::vector<std::string> words{python, path};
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
        std::cerr << who << ": the plotting script failed; the data files are complete\n";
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
