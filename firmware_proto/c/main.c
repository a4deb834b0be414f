/*
 * fwproto encode|decode [--can]: the cross-check filter, the C twin of `python -m firmware_proto`.
 * fwproto stream: hex chunks of one serial byte stream in, a JSON per decoded frame and a summary out.
 *
 * encode reads one JSON frame a line and prints its wire bytes as hex (--can: cansend notation); decode the
 * reverse. A rejected line prints {"error": kind, "field": ..., "message": ...}. The JSON reader understands
 * exactly the frame format of SPEC.md section 8 (and Python's NaN/Infinity literals) and checks in the same
 * order as firmware_proto/jsonio.py, so both programs name the same error for the same line.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fwproto.h"
#include "fwproto_si.h"
#include "jsonread.h"

#define MAX_LINE JR_MAX_TEXT

/* ---- JSON frame -> fwp_frame, in the order of firmware_proto/jsonio.py ---- */

typedef struct {
    fwp_status status;
    char field[96];
} check;

static fwp_status reject(check *c, fwp_status status, const char *path, const char *key) {
    c->status = status;
    c->field[0] = '\0';
    if (path != NULL && *path != '\0') {
        strncat(c->field, path, sizeof c->field - 1);
        if (key != NULL) strncat(c->field, ".", sizeof c->field - strlen(c->field) - 1);
    }
    if (key != NULL) strncat(c->field, key, sizeof c->field - strlen(c->field) - 1);
    return status;
}

static fwp_status object_keys(int node, const char *const *keys, const char *const *required, const char *path,
                              check *c) {
    int child;
    size_t i;
    if (jr_node(node)->type != J_OBJECT) return reject(c, FWP_E_JSON, path, NULL);
    for (child = jr_node(node)->first; child >= 0; child = jr_node(child)->next) {
        int known = 0;
        for (i = 0; keys[i] != NULL; i++) known |= strcmp(keys[i], jr_text(jr_node(child)->key)) == 0;
        if (!known) return reject(c, FWP_E_JSON, path, jr_text(jr_node(child)->key));
    }
    for (i = 0; required[i] != NULL; i++) {
        if (jr_member(node, required[i]) < 0) return reject(c, FWP_E_JSON, path, required[i]);
    }
    return FWP_OK;
}

static fwp_status integer_of(int object, const char *key, double minimum, double maximum, const char *path,
                             int32_t *out, check *c) {
    int node = jr_member(object, key);
    if (node < 0) {
        *out = 0;
        return FWP_OK;
    }
    if (jr_node(node)->type != J_NUMBER || !jr_node(node)->integer) return reject(c, FWP_E_VALUE, path, key);
    if (!(jr_node(node)->number >= minimum && jr_node(node)->number <= maximum)) return reject(c, FWP_E_VALUE, path, key);
    *out = (int32_t)jr_node(node)->number;
    return FWP_OK;
}

static fwp_status flag_of(int object, const char *key, const char *path, bool *out, check *c) {
    int node = jr_member(object, key);
    *out = false;
    if (node < 0) return FWP_OK;
    if (jr_node(node)->type != J_TRUE && jr_node(node)->type != J_FALSE) return reject(c, FWP_E_VALUE, path, key);
    *out = jr_node(node)->type == J_TRUE;
    return FWP_OK;
}

static fwp_status scaled_of(int object, const char *key, const char *path, int32_t *out, check *c) {
    int node = jr_member(object, key);
    *out = 0;
    if (node < 0) return FWP_OK;
    if (jr_node(node)->type != J_NUMBER) return reject(c, FWP_E_VALUE, path, key);
    if (fwp_si_quantise(fwp_si_field_named(key), jr_node(node)->number, out) != FWP_OK) {
        return reject(c, FWP_E_VALUE, path, key);
    }
    return FWP_OK;
}

static const char *const COMMAND_KEYS[] = {"robot_id", "vx", "vy", "omega", "kick", "kick_speed",
                                           "dribbler", "stop", "estop", NULL};
static const char *const TELEMETRY_KEYS[] = {"robot_id", "seq_echo", "battery", "ball_in_dribbler",
                                             "kicker_charged", "faults", NULL};
static const char *const FRAME_KEYS[] = {"seq", "commands", NULL};
static const char *const ROBOT_ID[] = {"robot_id", NULL};
static const char *const TELEMETRY_REQUIRED[] = {"robot_id", "seq_echo", NULL};
static const char *const TELEMETRY_ONLY[] = {"telemetry", NULL};
static const char *const KICKS[] = {"none", "flat", "chip"};

static fwp_status telemetry_from_json(int root, fwp_frame *frame, check *c) {
    int t = jr_member(root, "telemetry");
    int32_t robot_id = 0, seq = 0, battery = 0, faults = 0;
    if (object_keys(root, TELEMETRY_ONLY, TELEMETRY_ONLY, "", c) != FWP_OK) return c->status;
    if (object_keys(t, TELEMETRY_KEYS, TELEMETRY_REQUIRED, "telemetry", c) != FWP_OK) return c->status;
    frame->kind = FWP_KIND_TELEMETRY;
    if (integer_of(t, "robot_id", 0, 15, "telemetry", &robot_id, c) != FWP_OK ||
        flag_of(t, "ball_in_dribbler", "telemetry", &frame->telemetry.ball_in_dribbler, c) != FWP_OK ||
        flag_of(t, "kicker_charged", "telemetry", &frame->telemetry.kicker_charged, c) != FWP_OK ||
        integer_of(t, "seq_echo", 0, 65535, "telemetry", &seq, c) != FWP_OK ||
        scaled_of(t, "battery", "telemetry", &battery, c) != FWP_OK ||
        integer_of(t, "faults", 0, 255, "telemetry", &faults, c) != FWP_OK) {
        return c->status;
    }
    frame->telemetry.robot_id = (uint8_t)robot_id;
    frame->telemetry.seq_echo = (uint16_t)seq;
    frame->telemetry.battery = (uint16_t)battery;
    frame->telemetry.faults = (uint8_t)faults;
    return FWP_OK;
}

static fwp_status commands_from_json(int root, fwp_frame *frame, check *c) {
    int list, item, count = 0, node;
    int items[FWP_MAX_COMMANDS];
    char path[24];
    int32_t seq = 0;
    if (object_keys(root, FRAME_KEYS, FRAME_KEYS, "", c) != FWP_OK) return c->status;
    list = jr_member(root, "commands");
    if (jr_node(list)->type != J_ARRAY) return reject(c, FWP_E_JSON, NULL, "commands");
    /* pass 1, as jsonio builds its RobotCommands: structure and the kick name of every command */
    for (item = jr_node(list)->first; item >= 0; item = jr_node(item)->next, count++) {
        int kick;
        snprintf(path, sizeof path, "commands[%d]", count);
        if (object_keys(item, COMMAND_KEYS, ROBOT_ID, path, c) != FWP_OK) return c->status;
        kick = jr_member(item, "kick");
        if (kick >= 0) {
            if (jr_node(kick)->type != J_STRING) return reject(c, FWP_E_VALUE, path, "kick");
            if (strcmp(jr_text(jr_node(kick)->text), KICKS[0]) != 0 && strcmp(jr_text(jr_node(kick)->text), KICKS[1]) != 0 &&
                strcmp(jr_text(jr_node(kick)->text), KICKS[2]) != 0) {
                return reject(c, FWP_E_VALUE, path, "kick");
            }
        }
        if (count < (int)FWP_MAX_COMMANDS) items[count] = item;
    }
    /* pass 2, as RadioFrame.pack: seq, count, then each command's values and duplicates */
    node = jr_member(root, "seq");
    if (jr_node(node)->type != J_NUMBER || !jr_node(node)->integer || !(jr_node(node)->number >= 0 && jr_node(node)->number <= 65535)) {
        return reject(c, FWP_E_VALUE, NULL, "seq");
    }
    seq = (int32_t)jr_node(node)->number;
    if (count > (int)FWP_MAX_COMMANDS) return reject(c, FWP_E_VALUE, NULL, "commands");
    frame->kind = FWP_KIND_COMMANDS;
    frame->seq = (uint16_t)seq;
    frame->count = (uint8_t)count;
    for (item = 0; item < count; item++) {
        fwp_command *command = &frame->commands[item];
        int32_t robot_id = 0, vx = 0, vy = 0, omega = 0, kick_speed = 0, dribbler = 0;
        int kick = jr_member(items[item], "kick");
        int j;
        snprintf(path, sizeof path, "commands[%d]", item);
        if (integer_of(items[item], "robot_id", 0, 15, path, &robot_id, c) != FWP_OK ||
            flag_of(items[item], "stop", path, &command->stop, c) != FWP_OK ||
            flag_of(items[item], "estop", path, &command->estop, c) != FWP_OK ||
            scaled_of(items[item], "vx", path, &vx, c) != FWP_OK || scaled_of(items[item], "vy", path, &vy, c) != FWP_OK ||
            scaled_of(items[item], "omega", path, &omega, c) != FWP_OK ||
            scaled_of(items[item], "kick_speed", path, &kick_speed, c) != FWP_OK ||
            scaled_of(items[item], "dribbler", path, &dribbler, c) != FWP_OK) {
            return c->status;
        }
        command->robot_id = (uint8_t)robot_id;
        command->kick = FWP_KICK_NONE;
        for (j = 0; kick >= 0 && j < 3; j++) {
            if (strcmp(jr_text(jr_node(kick)->text), KICKS[j]) == 0) command->kick = (uint8_t)j;
        }
        command->vx = (int16_t)vx;
        command->vy = (int16_t)vy;
        command->omega = (int16_t)omega;
        command->kick_speed = (uint8_t)kick_speed;
        command->dribbler = (uint8_t)dribbler;
        for (j = 0; j < item; j++) {
            if (frame->commands[j].robot_id == command->robot_id) return reject(c, FWP_E_VALUE, path, "robot_id");
        }
    }
    return FWP_OK;
}

static fwp_status frame_from_json(const char *line, fwp_frame *frame, check *c) {
    int root = 0;
    const char *repeated = NULL;
    int parsed = jr_parse(line, &root, &repeated);
    if (parsed == 1) return reject(c, FWP_E_JSON, NULL, NULL);
    if (parsed == 2) return reject(c, FWP_E_JSON, NULL, repeated);
    if (jr_node(root)->type == J_OBJECT && jr_member(root, "telemetry") >= 0) return telemetry_from_json(root, frame, c);
    return commands_from_json(root, frame, c);
}

/* ---- output ---- */

static void print_double(double value) {
    char text[64];
    int digits;
    for (digits = 1; digits <= 17; digits++) { /* the shortest fixed notation that reads back exactly */
        snprintf(text, sizeof text, "%.*f", digits, value);
        if (strtod(text, NULL) == value) break;
    }
    fputs(text, stdout);
}

static const char *boolean(bool value) {
    return value ? "true" : "false";
}

static void print_frame(const fwp_frame *frame) {
    unsigned i;
    const fwp_si_field *vx = fwp_si_field_named("vx"), *vy = fwp_si_field_named("vy");
    const fwp_si_field *omega = fwp_si_field_named("omega"), *kick_speed = fwp_si_field_named("kick_speed");
    const fwp_si_field *dribbler = fwp_si_field_named("dribbler"), *battery = fwp_si_field_named("battery");
    if (frame->kind == FWP_KIND_TELEMETRY) {
        const fwp_telemetry *t = &frame->telemetry;
        printf("{\"telemetry\": {\"robot_id\": %u, \"seq_echo\": %u, \"battery\": ", t->robot_id, t->seq_echo);
        print_double(fwp_si_value(battery, t->battery));
        printf(", \"ball_in_dribbler\": %s, \"kicker_charged\": %s, \"faults\": %u}}\n", boolean(t->ball_in_dribbler),
               boolean(t->kicker_charged), t->faults);
        return;
    }
    printf("{\"seq\": %u, \"commands\": [", frame->seq);
    for (i = 0; i < frame->count; i++) {
        const fwp_command *c = &frame->commands[i];
        printf("%s{\"robot_id\": %u, \"vx\": ", i ? ", " : "", c->robot_id);
        print_double(fwp_si_value(vx, c->vx));
        fputs(", \"vy\": ", stdout);
        print_double(fwp_si_value(vy, c->vy));
        fputs(", \"omega\": ", stdout);
        print_double(fwp_si_value(omega, c->omega));
        printf(", \"kick\": \"%s\", \"kick_speed\": ", KICKS[c->kick]);
        print_double(fwp_si_value(kick_speed, c->kick_speed));
        fputs(", \"dribbler\": ", stdout);
        print_double(fwp_si_value(dribbler, c->dribbler));
        printf(", \"stop\": %s, \"estop\": %s}", boolean(c->stop), boolean(c->estop));
    }
    puts("]}");
}

static void print_error(fwp_status status, const char *field) {
    printf("{\"error\": \"%s\"", fwp_status_name(status));
    if (field != NULL && *field != '\0') {
        fputs(", \"field\": \"", stdout);
        for (; *field != '\0'; field++) { /* keys from the input may need escaping */
            unsigned char ch = (unsigned char)*field;
            if (ch == '"' || ch == '\\') printf("\\%c", ch);
            else if (ch < 0x20u) printf("\\u%04x", ch);
            else putchar(ch);
        }
        putchar('"');
    }
    printf(", \"message\": \"%s (fwproto)\"}\n", fwp_status_name(status));
}

/* ---- the filter ---- */

static char line[MAX_LINE + 2];
static uint8_t bytes[MAX_LINE / 2 + 1];

static int hex_bytes(const char *text, size_t length, uint8_t *out, size_t *n) {
    size_t i;
    if (length % 2u != 0u) return 0;
    for (i = 0; i < length; i += 2) {
        int hi = jr_hex_digit(text[i]), lo = jr_hex_digit(text[i + 1]);
        if (hi < 0 || lo < 0) return 0;
        out[i / 2] = (uint8_t)(hi * 16 + lo);
    }
    *n = length / 2;
    return 1;
}

static int is_space(char ch) {
    return ch == ' ' || ch == '\t' || ch == '\n' || ch == '\r' || ch == '\v' || ch == '\f';
}

static void encode_line(const char *text, int can) {
    fwp_frame frame;
    check c;
    fwp_error error;
    size_t i, n = 0;
    memset(&frame, 0, sizeof frame);
    if (frame_from_json(text, &frame, &c) != FWP_OK) {
        print_error(c.status, c.field);
        return;
    }
    if (can) {
        fwp_can_frame out[1 + FWP_MAX_COMMANDS];
        size_t j;
        if (fwp_can_encode(&frame, out, &n, &error) != FWP_OK) {
            print_error(error.status, error.field);
            return;
        }
        for (i = 0; i < n; i++) {
            printf("%s%03X#", i ? " " : "", out[i].id);
            for (j = 0; j < out[i].dlc; j++) printf("%02X", out[i].data[j]);
        }
        putchar('\n');
        return;
    }
    if (fwp_frame_encode(&frame, bytes, &n, &error) != FWP_OK) {
        print_error(error.status, error.field);
        return;
    }
    for (i = 0; i < n; i++) printf("%02x", bytes[i]);
    putchar('\n');
}

#define MAX_CAN_TOKENS (2 + FWP_MAX_COMMANDS) /* more decode exactly like this many (SPEC.md section 6) */

static void decode_can_line(char *text) {
    fwp_can_frame frames[MAX_CAN_TOKENS];
    size_t count = 0;
    fwp_frame frame;
    fwp_error error;
    char *token = text;
    while (*token != '\0') {
        char *end, *hash;
        size_t n = 0, ident_length;
        while (is_space(*token)) token++;
        if (*token == '\0') break;
        for (end = token; *end != '\0' && !is_space(*end); end++) {
        }
        hash = memchr(token, '#', (size_t)(end - token));
        ident_length = hash ? (size_t)(hash - token) : 0;
        {
            uint8_t *data = bytes; /* scratch: only the first 8 bytes of a token are kept */
            size_t data_length = hash ? (size_t)(end - hash - 1) : 0;
            unsigned id = 0;
            size_t i;
            int ok = hash != NULL && ident_length >= 1u && ident_length <= 3u;
            for (i = 0; ok && i < ident_length; i++) {
                ok = jr_hex_digit(token[i]) >= 0;
                id = id * 16u + (unsigned)jr_hex_digit(token[i]);
            }
            if (ok) ok = hex_bytes(hash + 1, data_length, data, &n);
            if (!ok) {
                print_error(FWP_E_HEX, NULL);
                return;
            }
            if (count < MAX_CAN_TOKENS) {
                frames[count].id = (uint16_t)id;
                frames[count].dlc = (uint8_t)(n > 8u ? 9u : n); /* 9: no legal length, rejected as can_length */
                memcpy(frames[count].data, data, n > 8u ? 8u : n);
            }
            count++;
        }
        token = end;
    }
    if (fwp_can_decode(frames, count < MAX_CAN_TOKENS ? count : MAX_CAN_TOKENS, &frame, &error) != FWP_OK) {
        print_error(error.status, error.field);
        return;
    }
    print_frame(&frame);
}

static void decode_line(char *text, int can) {
    fwp_frame frame;
    fwp_error error;
    size_t start = 0, end = strlen(text), n = 0;
    if (can) {
        decode_can_line(text);
        return;
    }
    while (start < end && is_space(text[start])) start++;
    while (end > start && is_space(text[end - 1])) end--;
    if (!hex_bytes(text + start, end - start, bytes, &n)) {
        print_error(FWP_E_HEX, NULL);
        return;
    }
    if (fwp_frame_decode(bytes, n, &frame, &error) != FWP_OK) {
        print_error(error.status, error.field);
        return;
    }
    print_frame(&frame);
}

/* stream: every line is the next chunk of one serial byte stream, pushed byte by byte through fwp_stream. */
static fwp_stream stream;

static void stream_line(char *text) {
    fwp_frame frame;
    fwp_error error;
    size_t start = 0, end = strlen(text), n = 0, i;
    while (start < end && is_space(text[start])) start++;
    while (end > start && is_space(text[end - 1])) end--;
    if (!hex_bytes(text + start, end - start, bytes, &n)) {
        print_error(FWP_E_HEX, NULL);
        return;
    }
    for (i = 0; i < n; i++) {
        if (fwp_stream_push(&stream, bytes[i], &frame, &error) == 1) print_frame(&frame);
    }
}

static void stream_summary(void) {
    int status, first = 1;
    printf("{\"frames\": %lu, \"errors\": {", (unsigned long)stream.frames);
    for (status = 1; status < FWP_STATUS_COUNT; status++) {
        if (stream.errors[status] != 0u) {
            printf("%s\"%s\": %lu", first ? "" : ", ", fwp_status_name((fwp_status)status),
                   (unsigned long)stream.errors[status]);
            first = 0;
        }
    }
    puts("}}");
}

int main(int argc, char **argv) {
    int can = 0, encode = -1, i;
    for (i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--can") == 0) can = 1;
        else if (strcmp(argv[i], "encode") == 0 && encode < 0) encode = 1;
        else if (strcmp(argv[i], "decode") == 0 && encode < 0) encode = 0;
        else if (strcmp(argv[i], "stream") == 0 && encode < 0) encode = 3;
        else encode = 2;
    }
    if (encode < 0 || encode == 2 || (encode == 3 && can)) {
        fputs("usage: fwproto encode|decode [--can] < lines, or fwproto stream < hex chunks\n", stderr);
        return 2;
    }
    if (encode == 3) {
        fwp_stream_init(&stream);
        while (fgets(line, sizeof line, stdin) != NULL) {
            stream_line(line);
        }
        stream_summary();
        return 0;
    }
    while (fgets(line, sizeof line, stdin) != NULL) {
        size_t length = strlen(line), k;
        int blank = 1;
        if (length > 0u && line[length - 1] != '\n' && !feof(stdin)) { /* longer than MAX_LINE: drop the rest */
            int ch;
            while ((ch = getchar()) != EOF && ch != '\n') {
            }
            print_error(encode ? FWP_E_JSON : FWP_E_HEX, NULL);
            continue;
        }
        for (k = 0; k < length; k++) blank &= is_space(line[k]);
        if (blank) continue;
        if (encode) encode_line(line, can);
        else decode_line(line, can);
        fflush(stdout);
    }
    return 0;
}
