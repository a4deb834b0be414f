/*
 * fwproto: the reference C99 codec of the robostack radio wire format (firmware_proto/SPEC.md).
 *
 * No malloc, no floating point, no I/O: records carry the integer codes of SPEC.md section 3 (vx in mm/s,
 * omega in units of 4 mrad/s, ...), so a robot without an FPU uses this file as it is. The host-side helpers
 * that turn SI doubles into codes live in fwproto_si.h (used by the fwproto cross-check program).
 */
#ifndef FWPROTO_H
#define FWPROTO_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#define FWP_PROTOCOL_VERSION 1u
#define FWP_MAX_COMMANDS 16u
#define FWP_COMMAND_SIZE 8u
#define FWP_TELEMETRY_SIZE 6u
#define FWP_CRC_SIZE 4u
#define FWP_COMMANDS_HEADER 5u
#define FWP_MIN_PAYLOAD (FWP_COMMANDS_HEADER + FWP_CRC_SIZE)
#define FWP_MAX_PAYLOAD (FWP_COMMANDS_HEADER + FWP_MAX_COMMANDS * FWP_COMMAND_SIZE + FWP_CRC_SIZE)
#define FWP_MAX_WIRE (FWP_MAX_PAYLOAD + FWP_MAX_PAYLOAD / 254u + 1u + 1u) /* COBS + delimiter */

#define FWP_KIND_COMMANDS 1u
#define FWP_KIND_TELEMETRY 2u

#define FWP_CAN_HEADER_ID 0x100u
#define FWP_CAN_COMMAND_BASE 0x110u
#define FWP_CAN_TELEMETRY_BASE 0x120u
#define FWP_CAN_HEADER_SIZE 4u

/* Why a frame was rejected; fwp_status_name() gives the ErrorKind string of the Python codec. */
typedef enum {
    FWP_OK = 0,
    FWP_E_VALUE,
    FWP_E_HEX,
    FWP_E_JSON,
    FWP_E_COBS,
    FWP_E_TRUNCATED,
    FWP_E_LENGTH,
    FWP_E_OVERSIZED,
    FWP_E_CRC,
    FWP_E_VERSION,
    FWP_E_FRAME_KIND,
    FWP_E_COUNT,
    FWP_E_RANGE,
    FWP_E_DUPLICATE,
    FWP_E_CAN_ID,
    FWP_E_CAN_LENGTH,
    FWP_STATUS_COUNT
} fwp_status;

/* A rejection: its kind and the field it concerns ("commands[2].vx"), empty when there is none. */
typedef struct {
    fwp_status status;
    char field[48];
} fwp_error;

enum { FWP_KICK_NONE = 0, FWP_KICK_FLAT = 1, FWP_KICK_CHIP = 2 };

/* One robot command, as codes (SPEC.md section 3.1). */
typedef struct {
    uint8_t robot_id;   /* 0..15 */
    uint8_t kick;       /* FWP_KICK_* */
    bool stop;
    bool estop;
    int16_t vx;         /* mm/s, -5000..5000 */
    int16_t vy;         /* mm/s, -5000..5000 */
    int16_t omega;      /* 4 mrad/s, -7500..7500 */
    uint8_t kick_speed; /* 0.05 m/s, 0..130 */
    uint8_t dribbler;   /* 1/50 of full speed, 0..50 */
} fwp_command;

/* One robot's telemetry, as codes (SPEC.md section 3.2). */
typedef struct {
    uint8_t robot_id;
    bool ball_in_dribbler;
    bool kicker_charged;
    uint16_t seq_echo;
    uint16_t battery;   /* mV, 0..60000 */
    uint8_t faults;     /* FWP_FAULT_* bits */
} fwp_telemetry;

typedef struct {
    uint8_t kind; /* FWP_KIND_COMMANDS or FWP_KIND_TELEMETRY */
    uint16_t seq;
    uint8_t count;
    fwp_command commands[FWP_MAX_COMMANDS];
    fwp_telemetry telemetry;
} fwp_frame;

typedef struct {
    uint16_t id;
    uint8_t dlc;
    uint8_t data[8];
} fwp_can_frame;

/* A serial receiver: push bytes one at a time; errors are counted per kind and the stream resynchronises. */
typedef struct {
    uint8_t buffer[FWP_MAX_WIRE];
    size_t length;
    bool discarding;
    uint32_t frames;
    uint32_t errors[FWP_STATUS_COUNT];
} fwp_stream;

const char *fwp_status_name(fwp_status status);

uint32_t fwp_crc32(const uint8_t *data, size_t length);
size_t fwp_cobs_encode(const uint8_t *in, size_t length, uint8_t *out);
fwp_status fwp_cobs_decode(const uint8_t *in, size_t length, uint8_t *out, size_t *out_length);

fwp_status fwp_command_pack(const fwp_command *command, uint8_t out[FWP_COMMAND_SIZE], unsigned index,
                            fwp_error *error);
fwp_status fwp_command_unpack(const uint8_t in[FWP_COMMAND_SIZE], fwp_command *command, const char *path,
                              fwp_error *error);
fwp_status fwp_telemetry_pack(const fwp_telemetry *telemetry, uint8_t out[FWP_TELEMETRY_SIZE], fwp_error *error);
fwp_status fwp_telemetry_unpack(const uint8_t in[FWP_TELEMETRY_SIZE], fwp_telemetry *telemetry, fwp_error *error);

/* Payload (version .. CRC) and serial wire (COBS + 0x00); `out` needs FWP_MAX_PAYLOAD / FWP_MAX_WIRE bytes. */
fwp_status fwp_frame_pack(const fwp_frame *frame, uint8_t *out, size_t *length, fwp_error *error);
fwp_status fwp_frame_unpack(const uint8_t *payload, size_t length, fwp_frame *frame, fwp_error *error);
fwp_status fwp_frame_encode(const fwp_frame *frame, uint8_t *wire, size_t *length, fwp_error *error);
fwp_status fwp_frame_decode(const uint8_t *wire, size_t length, fwp_frame *frame, fwp_error *error);

/* CAN: `out` needs 1 + FWP_MAX_COMMANDS frames. */
fwp_status fwp_can_encode(const fwp_frame *frame, fwp_can_frame *out, size_t *count, fwp_error *error);
fwp_status fwp_can_decode(const fwp_can_frame *frames, size_t count, fwp_frame *frame, fwp_error *error);

void fwp_stream_init(fwp_stream *stream);
/* 1: `frame` holds a decoded frame; 0: nothing yet; -1: a piece was rejected (`error` says why). */
int fwp_stream_push(fwp_stream *stream, uint8_t byte, fwp_frame *frame, fwp_error *error);

#endif
