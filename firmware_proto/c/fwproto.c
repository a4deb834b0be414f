/* The reference C99 codec of firmware_proto/SPEC.md: no malloc, no floating point, no I/O. */
#include "fwproto.h"

#include <string.h>

typedef struct {
    const char *name;
    unsigned offset;
    unsigned width;
    bool is_signed;
    int32_t code_min;
    int32_t code_max;
} fwp_field;

/* SPEC.md section 3: the same table as firmware_proto/fields.py, in codes. */
static const fwp_field COMMAND_FIELDS[] = {
    {"robot_id", 0, 4, false, 0, 15},
    {"kick", 4, 2, false, 0, 2},
    {"stop", 6, 1, false, 0, 1},
    {"estop", 7, 1, false, 0, 1},
    {"vx", 8, 14, true, -5000, 5000},
    {"vy", 22, 14, true, -5000, 5000},
    {"omega", 36, 14, true, -7500, 7500},
    {"kick_speed", 50, 8, false, 0, 130},
    {"dribbler", 58, 6, false, 0, 50},
};
#define COMMAND_FIELD_COUNT (sizeof COMMAND_FIELDS / sizeof COMMAND_FIELDS[0])

static const fwp_field TELEMETRY_FIELDS[] = {
    {"robot_id", 0, 4, false, 0, 15},
    {"ball_in_dribbler", 4, 1, false, 0, 1},
    {"kicker_charged", 5, 1, false, 0, 1},
    {"seq_echo", 8, 16, false, 0, 65535},
    {"battery", 24, 16, false, 0, 60000},
    {"faults", 40, 8, false, 0, 255},
};
#define TELEMETRY_FIELD_COUNT (sizeof TELEMETRY_FIELDS / sizeof TELEMETRY_FIELDS[0])

static const char *const STATUS_NAMES[FWP_STATUS_COUNT] = {
    "ok",     "value",      "hex",   "json",  "cobs",      "truncated", "length", "oversized",
    "crc",    "version",    "frame_kind", "count", "range", "duplicate", "can_id", "can_length",
};

const char *fwp_status_name(fwp_status status) {
    return (unsigned)status < FWP_STATUS_COUNT ? STATUS_NAMES[status] : "unknown";
}

/* ---- error paths: "commands[3].vx", built without printf ---- */

static void append(char *dst, size_t cap, const char *src) {
    size_t used = strlen(dst);
    while (*src != '\0' && used + 1 < cap) {
        dst[used++] = *src++;
    }
    dst[used] = '\0';
}

static void index_path(char *dst, size_t cap, const char *name, unsigned index) {
    char digits[12];
    size_t n = 0;
    char text[16];
    size_t i;
    do {
        digits[n++] = (char)('0' + index % 10u);
        index /= 10u;
    } while (index != 0u && n < sizeof digits);
    dst[0] = '\0';
    append(dst, cap, name);
    append(dst, cap, "[");
    for (i = 0; i < n; i++) {
        text[i] = digits[n - 1 - i];
    }
    text[n] = '\0';
    append(dst, cap, text);
    append(dst, cap, "]");
}

static fwp_status fail(fwp_error *error, fwp_status status, const char *path, const char *name) {
    if (error != NULL) {
        error->status = status;
        error->field[0] = '\0';
        if (path != NULL) {
            append(error->field, sizeof error->field, path);
        }
        if (name != NULL) {
            if (error->field[0] != '\0') {
                append(error->field, sizeof error->field, ".");
            }
            append(error->field, sizeof error->field, name);
        }
    }
    return status;
}

/* ---- CRC-32 (IEEE 802.3 / zlib): reflected poly 0xEDB88320, init and xorout 0xFFFFFFFF ---- */

uint32_t fwp_crc32(const uint8_t *data, size_t length) {
    uint32_t crc = 0xFFFFFFFFu;
    size_t i;
    unsigned bit;
    for (i = 0; i < length; i++) {
        crc ^= data[i];
        for (bit = 0; bit < 8u; bit++) {
            crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
        }
    }
    return crc ^ 0xFFFFFFFFu;
}

/* ---- COBS ---- */

size_t fwp_cobs_encode(const uint8_t *in, size_t length, uint8_t *out) {
    size_t code_at = 0, n = 1, i;
    uint8_t code = 1;
    bool full = false;
    for (i = 0; i < length; i++) {
        full = false;
        if (in[i] == 0u) {
            out[code_at] = code;
            code_at = n++;
            code = 1;
        } else {
            out[n++] = in[i];
            code++;
            if (code == 0xFFu) {
                out[code_at] = code;
                code_at = n++;
                code = 1;
                full = true;
            }
        }
    }
    if (full && length > 0u) {
        return n - 1; /* a full block implies no zero after it: no empty trailing block */
    }
    out[code_at] = code;
    return n;
}

fwp_status fwp_cobs_decode(const uint8_t *in, size_t length, uint8_t *out, size_t *out_length) {
    size_t index = 0, n = 0, i;
    while (index < length) {
        uint8_t code = in[index];
        size_t end = index + code;
        if (code == 0u || end > length) {
            return FWP_E_COBS;
        }
        for (i = index + 1; i < end; i++) {
            if (in[i] == 0u) {
                return FWP_E_COBS;
            }
            out[n++] = in[i];
        }
        index = end;
        if (code != 0xFFu && index < length) {
            out[n++] = 0u;
        }
    }
    *out_length = n;
    return FWP_OK;
}

/* ---- records: fields in a little-endian word ---- */

static uint64_t load_le(const uint8_t *in, size_t size) {
    uint64_t word = 0;
    size_t i;
    for (i = size; i > 0u; i--) {
        word = (word << 8) | in[i - 1];
    }
    return word;
}

static void store_le(uint64_t word, uint8_t *out, size_t size) {
    size_t i;
    for (i = 0; i < size; i++) {
        out[i] = (uint8_t)(word >> (8u * i));
    }
}

static uint64_t mask_of(unsigned width) {
    return width >= 64u ? ~(uint64_t)0 : (((uint64_t)1 << width) - 1u);
}

static fwp_status pack_fields(const fwp_field *fields, size_t count, const int32_t *codes, uint8_t *out,
                              size_t size, const char *path, fwp_error *error) {
    uint64_t word = 0;
    size_t i;
    for (i = 0; i < count; i++) {
        if (codes[i] < fields[i].code_min || codes[i] > fields[i].code_max) {
            return fail(error, FWP_E_VALUE, path, fields[i].name);
        }
        word |= ((uint64_t)(uint32_t)codes[i] & mask_of(fields[i].width)) << fields[i].offset;
    }
    store_le(word, out, size);
    return FWP_OK;
}

static fwp_status unpack_fields(const fwp_field *fields, size_t count, const uint8_t *in, size_t size,
                                int32_t *codes, const char *path, fwp_error *error) {
    uint64_t word = load_le(in, size), used = 0;
    size_t i;
    for (i = 0; i < count; i++) {
        used |= mask_of(fields[i].width) << fields[i].offset;
    }
    if ((word & mask_of(8u * (unsigned)size) & ~used) != 0u) {
        return fail(error, FWP_E_RANGE, path, NULL); /* a reserved bit is set */
    }
    for (i = 0; i < count; i++) {
        uint64_t raw = (word >> fields[i].offset) & mask_of(fields[i].width);
        int32_t code = (int32_t)raw;
        if (fields[i].is_signed && (raw >> (fields[i].width - 1u)) != 0u) {
            code = (int32_t)((int64_t)raw - ((int64_t)1 << fields[i].width));
        }
        if (code < fields[i].code_min || code > fields[i].code_max) {
            return fail(error, FWP_E_RANGE, path, fields[i].name);
        }
        codes[i] = code;
    }
    return FWP_OK;
}

fwp_status fwp_command_pack(const fwp_command *c, uint8_t out[FWP_COMMAND_SIZE], unsigned index,
                            fwp_error *error) {
    char path[24];
    int32_t codes[COMMAND_FIELD_COUNT];
    codes[0] = c->robot_id;
    codes[1] = c->kick;
    codes[2] = c->stop ? 1 : 0;
    codes[3] = c->estop ? 1 : 0;
    codes[4] = c->vx;
    codes[5] = c->vy;
    codes[6] = c->omega;
    codes[7] = c->kick_speed;
    codes[8] = c->dribbler;
    index_path(path, sizeof path, "commands", index);
    return pack_fields(COMMAND_FIELDS, COMMAND_FIELD_COUNT, codes, out, FWP_COMMAND_SIZE, path, error);
}

fwp_status fwp_command_unpack(const uint8_t in[FWP_COMMAND_SIZE], fwp_command *c, const char *path,
                              fwp_error *error) {
    int32_t codes[COMMAND_FIELD_COUNT];
    fwp_status status = unpack_fields(COMMAND_FIELDS, COMMAND_FIELD_COUNT, in, FWP_COMMAND_SIZE, codes, path, error);
    if (status != FWP_OK) {
        return status;
    }
    c->robot_id = (uint8_t)codes[0];
    c->kick = (uint8_t)codes[1];
    c->stop = codes[2] != 0;
    c->estop = codes[3] != 0;
    c->vx = (int16_t)codes[4];
    c->vy = (int16_t)codes[5];
    c->omega = (int16_t)codes[6];
    c->kick_speed = (uint8_t)codes[7];
    c->dribbler = (uint8_t)codes[8];
    return FWP_OK;
}

fwp_status fwp_telemetry_pack(const fwp_telemetry *t, uint8_t out[FWP_TELEMETRY_SIZE], fwp_error *error) {
    int32_t codes[TELEMETRY_FIELD_COUNT];
    codes[0] = t->robot_id;
    codes[1] = t->ball_in_dribbler ? 1 : 0;
    codes[2] = t->kicker_charged ? 1 : 0;
    codes[3] = t->seq_echo;
    codes[4] = t->battery;
    codes[5] = t->faults;
    return pack_fields(TELEMETRY_FIELDS, TELEMETRY_FIELD_COUNT, codes, out, FWP_TELEMETRY_SIZE, "telemetry",
                       error);
}

fwp_status fwp_telemetry_unpack(const uint8_t in[FWP_TELEMETRY_SIZE], fwp_telemetry *t, fwp_error *error) {
    int32_t codes[TELEMETRY_FIELD_COUNT];
    fwp_status status =
        unpack_fields(TELEMETRY_FIELDS, TELEMETRY_FIELD_COUNT, in, FWP_TELEMETRY_SIZE, codes, "telemetry", error);
    if (status != FWP_OK) {
        return status;
    }
    t->robot_id = (uint8_t)codes[0];
    t->ball_in_dribbler = codes[1] != 0;
    t->kicker_charged = codes[2] != 0;
    t->seq_echo = (uint16_t)codes[3];
    t->battery = (uint16_t)codes[4];
    t->faults = (uint8_t)codes[5];
    return FWP_OK;
}

/* ---- frames ---- */

static size_t seal(uint8_t *payload, size_t length) {
    store_le(fwp_crc32(payload, length), payload + length, FWP_CRC_SIZE);
    return length + FWP_CRC_SIZE;
}

static fwp_status check_duplicate(const fwp_frame *frame, unsigned index, fwp_error *error) {
    unsigned j;
    char path[24];
    for (j = 0; j < index; j++) {
        if (frame->commands[j].robot_id == frame->commands[index].robot_id) {
            index_path(path, sizeof path, "commands", index);
            return fail(error, FWP_E_DUPLICATE, path, "robot_id");
        }
    }
    return FWP_OK;
}

fwp_status fwp_frame_pack(const fwp_frame *frame, uint8_t *out, size_t *length, fwp_error *error) {
    unsigned i;
    fwp_status status;
    out[0] = FWP_PROTOCOL_VERSION;
    out[1] = frame->kind;
    if (frame->kind == FWP_KIND_TELEMETRY) {
        status = fwp_telemetry_pack(&frame->telemetry, out + 2, error);
        if (status == FWP_OK) {
            *length = seal(out, 2u + FWP_TELEMETRY_SIZE);
        }
        return status;
    }
    if (frame->kind != FWP_KIND_COMMANDS) {
        return fail(error, FWP_E_VALUE, "kind", NULL);
    }
    if (frame->count > FWP_MAX_COMMANDS) {
        return fail(error, FWP_E_VALUE, "commands", NULL);
    }
    out[2] = (uint8_t)(frame->seq & 0xFFu);
    out[3] = (uint8_t)(frame->seq >> 8);
    out[4] = frame->count;
    for (i = 0; i < frame->count; i++) {
        status = fwp_command_pack(&frame->commands[i], out + FWP_COMMANDS_HEADER + i * FWP_COMMAND_SIZE, i, error);
        if (status == FWP_OK && check_duplicate(frame, i, error) != FWP_OK) {
            if (error != NULL) {
                error->status = FWP_E_VALUE; /* on encoding a robot twice is the caller's mistake */
            }
            status = FWP_E_VALUE;
        }
        if (status != FWP_OK) {
            return status;
        }
    }
    *length = seal(out, FWP_COMMANDS_HEADER + (size_t)frame->count * FWP_COMMAND_SIZE);
    return FWP_OK;
}

fwp_status fwp_frame_unpack(const uint8_t *payload, size_t length, fwp_frame *frame, fwp_error *error) {
    unsigned i;
    char path[24];
    fwp_status status;
    if (length < FWP_MIN_PAYLOAD) {
        return fail(error, FWP_E_TRUNCATED, NULL, NULL);
    }
    if (fwp_crc32(payload, length - FWP_CRC_SIZE) != (uint32_t)load_le(payload + length - FWP_CRC_SIZE, FWP_CRC_SIZE)) {
        return fail(error, FWP_E_CRC, NULL, NULL);
    }
    if (payload[0] != FWP_PROTOCOL_VERSION) {
        return fail(error, FWP_E_VERSION, NULL, NULL);
    }
    frame->kind = payload[1];
    if (payload[1] == FWP_KIND_TELEMETRY) {
        if (length != 2u + FWP_TELEMETRY_SIZE + FWP_CRC_SIZE) {
            return fail(error, FWP_E_LENGTH, NULL, NULL);
        }
        return fwp_telemetry_unpack(payload + 2, &frame->telemetry, error);
    }
    if (payload[1] != FWP_KIND_COMMANDS) {
        return fail(error, FWP_E_FRAME_KIND, "kind", NULL);
    }
    if (payload[4] > FWP_MAX_COMMANDS) {
        return fail(error, FWP_E_COUNT, "count", NULL);
    }
    frame->count = payload[4];
    if (length != FWP_MIN_PAYLOAD + (size_t)frame->count * FWP_COMMAND_SIZE) {
        return fail(error, FWP_E_LENGTH, NULL, NULL);
    }
    frame->seq = (uint16_t)(payload[2] | (payload[3] << 8));
    for (i = 0; i < frame->count; i++) {
        index_path(path, sizeof path, "commands", i);
        status = fwp_command_unpack(payload + FWP_COMMANDS_HEADER + i * FWP_COMMAND_SIZE, &frame->commands[i], path,
                                    error);
        if (status == FWP_OK) {
            status = check_duplicate(frame, i, error);
        }
        if (status != FWP_OK) {
            return status;
        }
    }
    return FWP_OK;
}

fwp_status fwp_frame_encode(const fwp_frame *frame, uint8_t *wire, size_t *length, fwp_error *error) {
    uint8_t payload[FWP_MAX_PAYLOAD];
    size_t n = 0;
    fwp_status status = fwp_frame_pack(frame, payload, &n, error);
    if (status != FWP_OK) {
        return status;
    }
    n = fwp_cobs_encode(payload, n, wire);
    wire[n] = 0u;
    *length = n + 1u;
    return FWP_OK;
}

fwp_status fwp_frame_decode(const uint8_t *wire, size_t length, fwp_frame *frame, fwp_error *error) {
    uint8_t payload[FWP_MAX_WIRE];
    size_t n = 0;
    if (length == 0u || wire[length - 1] != 0u) {
        return fail(error, FWP_E_TRUNCATED, NULL, NULL);
    }
    if (length > FWP_MAX_WIRE) {
        return fail(error, FWP_E_OVERSIZED, NULL, NULL);
    }
    if (fwp_cobs_decode(wire, length - 1u, payload, &n) != FWP_OK) {
        return fail(error, FWP_E_COBS, NULL, NULL);
    }
    return fwp_frame_unpack(payload, n, frame, error);
}

/* ---- CAN ---- */

fwp_status fwp_can_encode(const fwp_frame *frame, fwp_can_frame *out, size_t *count, fwp_error *error) {
    uint8_t payload[FWP_MAX_PAYLOAD];
    size_t n = 0;
    unsigned i;
    fwp_status status = fwp_frame_pack(frame, payload, &n, error); /* the serial checks, in the same order */
    if (status != FWP_OK) {
        return status;
    }
    if (frame->kind == FWP_KIND_TELEMETRY) {
        out[0].id = (uint16_t)(FWP_CAN_TELEMETRY_BASE + frame->telemetry.robot_id);
        out[0].dlc = FWP_TELEMETRY_SIZE;
        memcpy(out[0].data, payload + 2, FWP_TELEMETRY_SIZE);
        *count = 1;
        return FWP_OK;
    }
    out[0].id = FWP_CAN_HEADER_ID;
    out[0].dlc = FWP_CAN_HEADER_SIZE;
    out[0].data[0] = FWP_PROTOCOL_VERSION;
    memcpy(out[0].data + 1, payload + 2, 3); /* seq (LE) and count */
    for (i = 0; i < frame->count; i++) {
        out[i + 1].id = (uint16_t)(FWP_CAN_COMMAND_BASE + frame->commands[i].robot_id);
        out[i + 1].dlc = FWP_COMMAND_SIZE;
        memcpy(out[i + 1].data, payload + FWP_COMMANDS_HEADER + i * FWP_COMMAND_SIZE, FWP_COMMAND_SIZE);
    }
    *count = 1u + frame->count;
    return FWP_OK;
}

static bool in_block(uint16_t id, unsigned base) {
    return id >= base && id < base + 16u;
}

fwp_status fwp_can_decode(const fwp_can_frame *frames, size_t count, fwp_frame *frame, fwp_error *error) {
    unsigned i;
    char path[24];
    fwp_status status;
    if (count == 0u) {
        return fail(error, FWP_E_TRUNCATED, NULL, NULL);
    }
    if (in_block(frames[0].id, FWP_CAN_TELEMETRY_BASE) && count == 1u) {
        if (frames[0].dlc != FWP_TELEMETRY_SIZE) {
            return fail(error, FWP_E_CAN_LENGTH, NULL, NULL);
        }
        frame->kind = FWP_KIND_TELEMETRY;
        status = fwp_telemetry_unpack(frames[0].data, &frame->telemetry, error);
        if (status == FWP_OK && frame->telemetry.robot_id != frames[0].id - FWP_CAN_TELEMETRY_BASE) {
            status = fail(error, FWP_E_CAN_ID, NULL, NULL);
        }
        return status;
    }
    if (frames[0].id != FWP_CAN_HEADER_ID) {
        return fail(error, FWP_E_CAN_ID, NULL, NULL);
    }
    if (frames[0].dlc != FWP_CAN_HEADER_SIZE) {
        return fail(error, FWP_E_CAN_LENGTH, NULL, NULL);
    }
    if (frames[0].data[0] != FWP_PROTOCOL_VERSION) {
        return fail(error, FWP_E_VERSION, NULL, NULL);
    }
    if (frames[0].data[3] > FWP_MAX_COMMANDS) {
        return fail(error, FWP_E_COUNT, "count", NULL);
    }
    frame->kind = FWP_KIND_COMMANDS;
    frame->seq = (uint16_t)(frames[0].data[1] | (frames[0].data[2] << 8));
    frame->count = frames[0].data[3];
    if (count - 1u != frame->count) {
        return fail(error, FWP_E_LENGTH, NULL, NULL);
    }
    for (i = 0; i < frame->count; i++) {
        const fwp_can_frame *can = &frames[i + 1];
        index_path(path, sizeof path, "commands", i);
        if (!in_block(can->id, FWP_CAN_COMMAND_BASE)) {
            return fail(error, FWP_E_CAN_ID, path, NULL);
        }
        if (can->dlc != FWP_COMMAND_SIZE) {
            return fail(error, FWP_E_CAN_LENGTH, NULL, NULL);
        }
        status = fwp_command_unpack(can->data, &frame->commands[i], path, error);
        if (status != FWP_OK) {
            return status;
        }
        if (frame->commands[i].robot_id != can->id - FWP_CAN_COMMAND_BASE) {
            return fail(error, FWP_E_CAN_ID, path, NULL);
        }
        status = check_duplicate(frame, i, error);
        if (status != FWP_OK) {
            return status;
        }
    }
    return FWP_OK;
}

/* ---- serial stream ---- */

void fwp_stream_init(fwp_stream *stream) {
    memset(stream, 0, sizeof *stream);
}

static int reject(fwp_stream *stream, fwp_error *error, fwp_status status) {
    stream->errors[status]++;
    if (error != NULL) {
        error->status = status;
    }
    return -1;
}

int fwp_stream_push(fwp_stream *stream, uint8_t byte, fwp_frame *frame, fwp_error *error) {
    uint8_t payload[FWP_MAX_WIRE];
    size_t n = 0;
    fwp_status status;
    if (byte != 0u) {
        if (stream->discarding) {
            return 0;
        }
        if (stream->length + 2u > FWP_MAX_WIRE) { /* this byte and a delimiter would not fit */
            stream->length = 0;
            stream->discarding = true;
            fail(error, FWP_E_OVERSIZED, NULL, NULL);
            return reject(stream, error, FWP_E_OVERSIZED);
        }
        stream->buffer[stream->length++] = byte;
        return 0;
    }
    if (stream->discarding || stream->length == 0u) {
        stream->discarding = false; /* end of an oversized run, or back-to-back delimiters */
        return 0;
    }
    n = stream->length;
    stream->length = 0;
    if (fwp_cobs_decode(stream->buffer, n, payload, &n) != FWP_OK) {
        fail(error, FWP_E_COBS, NULL, NULL);
        return reject(stream, error, FWP_E_COBS);
    }
    status = fwp_frame_unpack(payload, n, frame, error);
    if (status != FWP_OK) {
        return reject(stream, error, status);
    }
    stream->frames++;
    return 1;
}
