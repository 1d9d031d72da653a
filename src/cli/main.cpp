// ripples: thin command-line front end over libripples. Exit status 0 on success, 2 on bad
// input (with a message naming file, key, value and what is allowed), 1 on internal errors.
#include "commands.hpp"

#include "ripples/error.hpp"
#include "ripples/io/output.hpp"
#include "ripples/math/gsl_setup.hpp"

#include <exception>
#include <new>
#include <string>
#include <iostream>

int main(int argc, char** argv) {
    ripples::math::quiet_gsl_errors();
    CLI::App app{"ripples " + ripples::io::version() +
                 ": emergence of aeolian impact ripples (Lester et al.). Lengths in grain diameters d."};
    app.require_subcommand(1);
    app.set_version_flag("--version", ripples::io::version());
    ripples::cli::add_dispersion_command(app);
    ripples::cli::add_sweep_command(app);
    ripples::cli::add_splash_command(app);
    ripples::cli::add_calibrate_command(app, argc, argv);
    ripples::cli::add_dem_command(app, argc, argv);
    ripples::cli::add_impact_command(app, argc, argv);
    ripples::cli::add_growth_command(app, argc, argv);
    if (argc > 1 &&
        argv[1][0] != '-') {  // name an unknown subcommand instead of CLI11's "a subcommand is required"
        bool found = false;
        std::string names;
        for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; })) {
            names += (names.empty() ? "" : ", ") + sub->get_name();
            found = found || sub->get_name() == argv[1];
        }
        if (!found) {
            std::cerr << "ripples: error: unknown subcommand '" << argv[1] << "'; allowed: " << names << "\n";
            return 2;
        }
    }
    try {
        app.parse(argc, argv);
    } catch (const CLI::Success& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        app.exit(e);
        return 2;
    } catch (const ripples::InputError& e) {
        std::cerr << "ripples: error: " << e.what() << "\n";
        return 2;
    } catch (const std::bad_alloc&) {
        std::cerr
            << "ripples: error: out of memory: the request needs more memory than this process may use\n";
        return 2;
    } catch (const std::exception& e) {
        std::cerr << "ripples: internal error: " << e.what() << "\n";
        return 1;
    }
    return 0;
}
