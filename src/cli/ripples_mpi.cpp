// ripples-mpi: the sweep subcommand spread over MPI ranks (point i on rank i mod size);
// rank 0 gathers the rows and writes the same files a serial `ripples sweep` writes.
#include "commands.hpp"

#include "ripples/error.hpp"
#include "ripples/io/output.hpp"
#include "ripples/math/gsl_setup.hpp"

#ifdef RIPPLES_HAVE_LAMMPS
#include "ripples/dem/lammps_engine.hpp"
#endif

#include <mpi.h>

#include <iostream>
#include <sstream>

namespace {

// Every rank sends "index<TAB>row" lines for the rows it computed; rank 0 merges them.
void gather(std::vector<std::string>& rows) {
    int rank = 0, size = 1;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &size);
    std::string mine;
    for (std::size_t i = 0; i < rows.size(); ++i)
        if (!rows[i].empty()) mine += std::to_string(i) + "\t" + rows[i] + "\n";
    int length = static_cast<int>(mine.size());
    std::vector<int> lengths(size), offsets(size);
    MPI_Gather(&length, 1, MPI_INT, lengths.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
    std::string all;
    if (rank == 0) {
        int total = 0;
        for (int r = 0; r < size; ++r) {
            offsets[r] = total;
            total += lengths[r];
        }
        all.resize(total);
    }
    MPI_Gatherv(mine.data(), length, MPI_CHAR, all.data(), lengths.data(), offsets.data(), MPI_CHAR, 0,
                MPI_COMM_WORLD);
    if (rank != 0) return;
    std::istringstream in(all);
    for (std::string line; std::getline(in, line);) {
        const auto tab = line.find('\t');
        rows[std::stoull(line.substr(0, tab))] = line.substr(tab + 1);
    }
}

}  // namespace

int main(int argc, char** argv) {
    MPI_Init(&argc, &argv);
    ripples::math::quiet_gsl_errors();
    auto& d = ripples::cli::distribution();
    MPI_Comm_rank(MPI_COMM_WORLD, &d.rank);
    MPI_Comm_size(MPI_COMM_WORLD, &d.size);
    d.gather = gather;
    d.mpi = true;
#ifdef RIPPLES_HAVE_LAMMPS
    d.lammps_dem = [](const ripples::dem::RunOptions& o) { return ripples::dem::lammps::run(o, MPI_COMM_WORLD); };
#endif
    CLI::App app{"ripples-mpi " + ripples::io::version() +
                 ": ripples sweep and dem --engine lammps over MPI ranks"};
    app.require_subcommand(1);
    ripples::cli::add_sweep_command(app);
    ripples::cli::add_dem_command(app, argc, argv);
    int status = 0;
    try {
        app.parse(argc, argv);
    } catch (const CLI::Success& e) {
        status = app.exit(e);
    } catch (const CLI::ParseError& e) {
        if (d.rank == 0) app.exit(e);
        status = 2;
    } catch (const ripples::InputError& e) {
        if (d.rank == 0) std::cerr << "ripples-mpi: error: " << e.what() << "\n";
        status = 2;
    } catch (const std::exception& e) {
        std::cerr << "ripples-mpi: internal error (rank " << d.rank << "): " << e.what() << "\n";
        MPI_Abort(MPI_COMM_WORLD, 1);
    }
    MPI_Finalize();
    return status;
}
