#include "ripples/math/gsl_setup.hpp"

#include <gsl/gsl_errno.h>

namespace ripples::math {
void quiet_gsl_errors() {
    static const bool done = [] {
        gsl_set_error_handler_off();
        return true;
    }();
    (void)done;
}
}  // namespace ripples::math
