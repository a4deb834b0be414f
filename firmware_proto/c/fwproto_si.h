/*
 * Host-side helpers: SI values (doubles) to and from the integer codes of fwproto.h, with the quantisation of
 * SPEC.md section 3: code = lround(value * per_unit) after a range check on the value; value = code / per_unit.
 * A robot that has an FPU may use these too; fwproto.c itself needs no floating point.
 */
#ifndef FWPROTO_SI_H
#define FWPROTO_SI_H

#include <stdint.h>

#include "fwproto.h"

typedef struct {
    const char *name;
    int32_t per_unit;
    double minimum;
    double maximum;
} fwp_si_field;

/* Scaled fields, by name; NULL when `name` is not one. */
const fwp_si_field *fwp_si_field_named(const char *name);

/* FWP_OK and `*code`, or FWP_E_VALUE for NaN, +-inf and values outside [minimum, maximum]. */
fwp_status fwp_si_quantise(const fwp_si_field *field, double value, int32_t *code);

double fwp_si_value(const fwp_si_field *field, int32_t code);

#endif
