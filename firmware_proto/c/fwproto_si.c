/* SI <-> code conversion (SPEC.md section 3): the one place the C side uses floating point. */
#include "fwproto_si.h"

#include <math.h>
#include <string.h>

static const fwp_si_field SI_FIELDS[] = {
    {"vx", 1000, -5.0, 5.0},        {"vy", 1000, -5.0, 5.0},       {"omega", 250, -30.0, 30.0},
    {"kick_speed", 20, 0.0, 6.5}, {"dribbler", 50, 0.0, 1.0},    {"battery", 1000, 0.0, 60.0},
};

const fwp_si_field *fwp_si_field_named(const char *name) {
    size_t i;
    for (i = 0; i < sizeof SI_FIELDS / sizeof SI_FIELDS[0]; i++) {
        if (strcmp(SI_FIELDS[i].name, name) == 0) {
            return &SI_FIELDS[i];
        }
    }
    return NULL;
}

fwp_status fwp_si_quantise(const fwp_si_field *field, double value, int32_t *code) {
    if (!isfinite(value) || value < field->minimum || value > field->maximum) {
        return FWP_E_VALUE;
    }
    /* One IEEE-754 product, then round half away from zero: exactly Python's round_half_away(value * k). */
    *code = (int32_t)lround(value * (double)field->per_unit);
    return FWP_OK;
}

double fwp_si_value(const fwp_si_field *field, int32_t code) {
    return (double)code / (double)field->per_unit;
}
