#include "ripples/io/netcdf.hpp"

#include "ripples/error.hpp"

#include <netcdf.h>
#include <unistd.h>

#include <cstdio>

namespace ripples::io {
namespace {

void ok(int status, const std::string& path, const char* what) {
    if (status != NC_NOERR) throw InputError(path + ": NetCDF " + what + ": " + nc_strerror(status));
}

void text(int nc, int var, const char* name, const std::string& value, const std::string& path) {
    ok(nc_put_att_text(nc, var, name, value.size(), value.c_str()), path, "attribute");
}

// Definitions and data of an open file; errors name the final path.
void define_and_write(int nc, const std::string& path, const SpaceTime& d) {
    int dim_t, dim_x, var_t, var_x, var_z;
    ok(nc_def_dim(nc, "time", d.t.size(), &dim_t), path, "dimension");
    ok(nc_def_dim(nc, "x", d.x.size(), &dim_x), path, "dimension");
    ok(nc_def_var(nc, "time", NC_DOUBLE, 1, &dim_t, &var_t), path, "variable");
    ok(nc_def_var(nc, "x", NC_DOUBLE, 1, &dim_x, &var_x), path, "variable");
    const int dims[2] = {dim_t, dim_x};
    ok(nc_def_var(nc, "Z", NC_FLOAT, 2, dims, &var_z), path, "variable");
    ok(nc_def_var_deflate(nc, var_z, 1, 1, 4), path, "compression");
    // Lengths are in grain diameters and time in d/phi0: dimensionless for UDUNITS ("1").
    text(nc, var_t, "units", "1", path);
    text(nc, var_t, "long_name", d.time_long_name, path);
    text(nc, var_t, "axis", "T", path);
    text(nc, var_x, "units", "1", path);
    text(nc, var_x, "long_name", "along-wind position in grain diameters d (cell centres)", path);
    text(nc, var_x, "axis", "X", path);
    text(nc, var_z, "units", "1", path);
    text(nc, var_z, "long_name", "bed height Z in grain diameters d", path);
    text(nc, NC_GLOBAL, "Conventions", "CF-1.8", path);
    for (const auto& [k, v] : d.attributes) text(nc, NC_GLOBAL, k.c_str(), v, path);
    ok(nc_enddef(nc), path, "define");
    ok(nc_put_var_double(nc, var_t, d.t.data()), path, "write");
    ok(nc_put_var_double(nc, var_x, d.x.data()), path, "write");
    ok(nc_put_var_float(nc, var_z, d.z.data()), path, "write");
}

void write_file(const std::string& tmp, const std::string& path, const SpaceTime& d) {
    int nc = -1;
    ok(nc_create(tmp.c_str(), NC_CLOBBER | NC_NETCDF4, &nc), path, "create");
    try {
        define_and_write(nc, path, d);
    } catch (...) {
        nc_abort(nc);
        throw;
    }
    ok(nc_close(nc), path, "close");
}

}  // namespace

void write_spacetime(const std::string& path, const SpaceTime& d) {
    if (d.z.size() != d.x.size() * d.t.size())
        throw InputError(path + ": space-time array has the wrong size");
    const std::string tmp = path + ".tmp." + std::to_string(::getpid());
    try {
        write_file(tmp, path, d);
    } catch (...) {
        std::remove(tmp.c_str());  // a failed write leaves nothing behind
        throw;
    }
    if (std::rename(tmp.c_str(), path.c_str()) != 0) {
        std::remove(tmp.c_str());
        throw InputError(path + ": cannot rename the NetCDF file into place");
    }
}

SpaceTime read_spacetime(const std::string& path) {
    SpaceTime d;
    int nc, dim_t, dim_x, var_t, var_x, var_z, natts;
    std::size_t nt, nx;
    ok(nc_open(path.c_str(), NC_NOWRITE, &nc), path, "open");
    struct Closer {
        int id;
        ~Closer() { nc_close(id); }
    } closer{nc};
    ok(nc_inq_dimid(nc, "time", &dim_t), path, "dimension time");
    ok(nc_inq_dimid(nc, "x", &dim_x), path, "dimension x");
    ok(nc_inq_dimlen(nc, dim_t, &nt), path, "dimension");
    ok(nc_inq_dimlen(nc, dim_x, &nx), path, "dimension");
    ok(nc_inq_varid(nc, "time", &var_t), path, "variable time");
    ok(nc_inq_varid(nc, "x", &var_x), path, "variable x");
    ok(nc_inq_varid(nc, "Z", &var_z), path, "variable Z");
    d.t.resize(nt);
    d.x.resize(nx);
    d.z.resize(nt * nx);
    ok(nc_get_var_double(nc, var_t, d.t.data()), path, "read");
    ok(nc_get_var_double(nc, var_x, d.x.data()), path, "read");
    ok(nc_get_var_float(nc, var_z, d.z.data()), path, "read");
    // The global text attributes (units, parameters, seed, command), as written.
    ok(nc_inq_natts(nc, &natts), path, "attributes");
    for (int a = 0; a < natts; ++a) {
        char name[NC_MAX_NAME + 1];
        nc_type type;
        std::size_t len;
        ok(nc_inq_attname(nc, NC_GLOBAL, a, name), path, "attribute");
        ok(nc_inq_att(nc, NC_GLOBAL, name, &type, &len), path, "attribute");
        if (type != NC_CHAR) continue;
        std::string value(len, '\0');
        if (len > 0) ok(nc_get_att_text(nc, NC_GLOBAL, name, value.data()), path, "attribute");
        d.attributes[name] = value;
    }
    return d;
}

}  // namespace ripples::io
