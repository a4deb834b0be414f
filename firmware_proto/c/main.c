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

#define MAX_LINE (1u << 20)
#define MAX_NODES 4096
#define MAX_DEPTH 512

/* ---- a fixed-pool JSON document ---- */

typedef enum { J_NULL, J_FALSE, J_TRUE, J_NUMBER, J_STRING, J_ARRAY, J_OBJECT } jtype;

typedef struct {
    jtype type;
    double number;
    int integer;   /* a JSON number without fraction or exponent */
    size_t text;   /* J_STRING: offset of the NUL-terminated value in `strings` */
    size_t key;    /* object members: offset of the key in `strings` */
    int first;     /* arrays, objects: first child, or -1 */
    int next;      /* next sibling, or -1 */
} jnode;

static jnode nodes[MAX_NODES];
static int node_count;
static char strings[MAX_LINE + 16];
static size_t strings_used;
static const char *cursor;
static char json_field[48]; /* the key of a repeated-key error */
static int json_failed;
static int json_duplicate;

static void json_error(void) {
    json_failed = 1;
}

static void skip_ws(void) {
    while (*cursor == ' ' || *cursor == '\t' || *cursor == '\n' || *cursor == '\r') {
        cursor++;
    }
}

static int new_node(jtype type) {
    if (node_count >= MAX_NODES) {
        json_error();
        return 0;
    }
    nodes[node_count].type = type;
    nodes[node_count].first = -1;
    nodes[node_count].next = -1;
    nodes[node_count].integer = 0;
    return node_count++;
}

static int hex_digit(char c) {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
}

static void put_utf8(unsigned long cp) {
    if (cp < 0x80u) {
        strings[strings_used++] = (char)cp;
    } else if (cp < 0x800u) {
        strings[strings_used++] = (char)(0xC0u | (cp >> 6));
        strings[strings_used++] = (char)(0x80u | (cp & 0x3Fu));
    } else {
        strings[strings_used++] = (char)(0xE0u | (cp >> 12));
        strings[strings_used++] = (char)(0x80u | ((cp >> 6) & 0x3Fu));
        strings[strings_used++] = (char)(0x80u | (cp & 0x3Fu));
    }
}

static size_t parse_string(void) {
    size_t start = strings_used;
    cursor++; /* the opening quote */
    while (!json_failed) {
        unsigned char c = (unsigned char)*cursor;
        if (c == '"') {
            cursor++;
            break;
        }
        if (c < 0x20u) { /* includes the end of the line: strict JSON has no raw control characters */
            json_error();
            break;
        }
        if (c != '\\') {
            strings[strings_used++] = (char)c;
            cursor++;
            continue;
        }
        cursor++;
        switch (*cursor) {
        case '"': case '\\': case '/': strings[strings_used++] = *cursor; break;
        case 'b': strings[strings_used++] = '\b'; break;
        case 'f': strings[strings_used++] = '\f'; break;
        case 'n': strings[strings_used++] = '\n'; break;
        case 'r': strings[strings_used++] = '\r'; break;
        case 't': strings[strings_used++] = '\t'; break;
        case 'u': {
            unsigned long cp = 0;
            int i;
            for (i = 1; i <= 4; i++) {
                int d = hex_digit(cursor[i]);
                if (d < 0) {
                    json_error();
                    return start;
                }
                cp = cp * 16u + (unsigned long)d;
            }
            put_utf8(cp);
            cursor += 4;
            break;
        }
        default: json_error(); return start;
        }
        cursor++;
    }
    strings[strings_used++] = '\0';
    return start;
}

static int is_digit(char c) {
    return c >= '0' && c <= '9';
}

static int parse_number(int node) {
    const char *start = cursor;
    char *end = NULL;
    int integer = 1;
    if (*cursor == '-') cursor++;
    if (strncmp(cursor, "Infinity", 8) == 0) {
        cursor += 8;
        nodes[node].number = *start == '-' ? -HUGE_VAL : HUGE_VAL;
        return 1;
    }
    if (*cursor == '0') {
        cursor++;
    } else if (is_digit(*cursor)) {
        while (is_digit(*cursor)) cursor++;
    } else {
        return 0;
    }
    if (*cursor == '.' && is_digit(cursor[1])) {
        integer = 0;
        cursor++;
        while (is_digit(*cursor)) cursor++;
    }
    if ((*cursor == 'e' || *cursor == 'E') &&
        (is_digit(cursor[1]) || ((cursor[1] == '+' || cursor[1] == '-') && is_digit(cursor[2])))) {
        integer = 0;
        cursor += 2;
        while (is_digit(*cursor)) cursor++;
    }
    nodes[node].number = strtod(start, &end);
    nodes[node].integer = integer;
    return end == cursor;
}

static int parse_value(int depth);

static int parse_container(int node, char close, int depth) {
    int last = -1;
    cursor++;
    skip_ws();
    if (*cursor == close) {
        cursor++;
        return node;
    }
    for (;;) {
        size_t key = 0;
        int child;
        if (close == '}') {
            int sibling;
            if (*cursor != '"') {
                json_error();
                return node;
            }
            key = parse_string();
            skip_ws();
            if (json_failed || *cursor != ':') {
                json_error();
                return node;
            }
            cursor++;
            for (sibling = nodes[node].first; sibling >= 0; sibling = nodes[sibling].next) {
                if (!json_duplicate && strcmp(strings + nodes[sibling].key, strings + key) == 0) {
                    json_duplicate = -1; /* reported when the object closes, as Python's hook does */
                }
            }
        }
        skip_ws();
        child = parse_value(depth + 1);
        if (json_failed) {
            return node;
        }
        nodes[child].key = key;
        if (last < 0) {
            nodes[node].first = child;
        } else {
            nodes[last].next = child;
        }
        last = child;
        if (json_duplicate == -1) {
            json_duplicate = node + 1;
            json_field[0] = '\0';
            strncat(json_field, strings + key, sizeof json_field - 1);
        }
        skip_ws();
        if (*cursor == ',') {
            cursor++;
            skip_ws();
            continue;
        }
        if (*cursor == close) {
            cursor++;
            if (json_duplicate == node + 1) {
                json_failed = 2; /* a repeated key: error "json" naming the key */
            }
            return node;
        }
        json_error();
        return node;
    }
}

static int parse_value(int depth) {
    int node;
    if (depth > MAX_DEPTH) {
        json_error();
        return 0;
    }
    skip_ws();
    switch (*cursor) {
    case '{': node = new_node(J_OBJECT); return json_failed ? 0 : parse_container(node, '}', depth);
    case '[': node = new_node(J_ARRAY); return json_failed ? 0 : parse_container(node, ']', depth);
    case '"': node = new_node(J_STRING); if (!json_failed) nodes[node].text = parse_string(); return node;
    default: break;
    }
    if (strncmp(cursor, "true", 4) == 0) { cursor += 4; return new_node(J_TRUE); }
    if (strncmp(cursor, "false", 5) == 0) { cursor += 5; return new_node(J_FALSE); }
    if (strncmp(cursor, "null", 4) == 0) { cursor += 4; return new_node(J_NULL); }
    node = new_node(J_NUMBER);
    if (json_failed) return 0;
    if (strncmp(cursor, "NaN", 3) == 0) {
        cursor += 3;
        nodes[node].number = NAN;
        return node;
    }
    if (!parse_number(node)) json_error();
    return node;
}

/* 0: parsed; 1: syntax error; 2: repeated key (json_field names it). */
static int parse_document(const char *text, int *root) {
    node_count = 0;
    strings_used = 0;
    json_failed = 0;
    json_duplicate = 0;
    cursor = text;
    *root = parse_value(0);
    if (json_failed) return json_failed;
    skip_ws();
    return *cursor == '\0' ? 0 : 1;
}

static int member(int object, const char *key) {
    int child;
    for (child = nodes[object].first; child >= 0; child = nodes[child].next) {
        if (strcmp(strings + nodes[child].key, key) == 0) return child;
    }
    return -1;
}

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
    if (nodes[node].type != J_OBJECT) return reject(c, FWP_E_JSON, path, NULL);
    for (child = nodes[node].first; child >= 0; child = nodes[child].next) {
        int known = 0;
        for (i = 0; keys[i] != NULL; i++) known |= strcmp(keys[i], strings + nodes[child].key) == 0;
        if (!known) return reject(c, FWP_E_JSON, path, strings + nodes[child].key);
    }
    for (i = 0; required[i] != NULL; i++) {
        if (member(node, required[i]) < 0) return reject(c, FWP_E_JSON, path, required[i]);
    }
    return FWP_OK;
}

static fwp_status integer_of(int object, const char *key, double minimum, double maximum, const char *path,
                             int32_t *out, check *c) {
    int node = member(object, key);
    if (node < 0) {
        *out = 0;
        return FWP_OK;
    }
    if (nodes[node].type != J_NUMBER || !nodes[node].integer) return reject(c, FWP_E_VALUE, path, key);
    if (!(nodes[node].number >= minimum && nodes[node].number <= maximum)) return reject(c, FWP_E_VALUE, path, key);
    *out = (int32_t)nodes[node].number;
    return FWP_OK;
}

static fwp_status flag_of(int object, const char *key, const char *path, bool *out, check *c) {
    int node = member(object, key);
    *out = false;
    if (node < 0) return FWP_OK;
    if (nodes[node].type != J_TRUE && nodes[node].type != J_FALSE) return reject(c, FWP_E_VALUE, path, key);
    *out = nodes[node].type == J_TRUE;
    return FWP_OK;
}

static fwp_status scaled_of(int object, const char *key, const char *path, int32_t *out, check *c) {
    int node = member(object, key);
    *out = 0;
    if (node < 0) return FWP_OK;
    if (nodes[node].type != J_NUMBER) return reject(c, FWP_E_VALUE, path, key);
    if (fwp_si_quantise(fwp_si_field_named(key), nodes[node].number, out) != FWP_OK) {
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
    int t = member(root, "telemetry");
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
    list = member(root, "commands");
    if (nodes[list].type != J_ARRAY) return reject(c, FWP_E_JSON, NULL, "commands");
    /* pass 1, as jsonio builds its RobotCommands: structure and the kick name of every command */
    for (item = nodes[list].first; item >= 0; item = nodes[item].next, count++) {
        int kick;
        snprintf(path, sizeof path, "commands[%d]", count);
        if (object_keys(item, COMMAND_KEYS, ROBOT_ID, path, c) != FWP_OK) return c->status;
        kick = member(item, "kick");
        if (kick >= 0) {
            if (nodes[kick].type != J_STRING) return reject(c, FWP_E_VALUE, path, "kick");
            if (strcmp(strings + nodes[kick].text, KICKS[0]) != 0 && strcmp(strings + nodes[kick].text, KICKS[1]) != 0 &&
                strcmp(strings + nodes[kick].text, KICKS[2]) != 0) {
                return reject(c, FWP_E_VALUE, path, "kick");
            }
        }
        if (count < (int)FWP_MAX_COMMANDS) items[count] = item;
    }
    /* pass 2, as RadioFrame.pack: seq, count, then each command's values and duplicates */
    node = member(root, "seq");
    if (nodes[node].type != J_NUMBER || !nodes[node].integer || !(nodes[node].number >= 0 && nodes[node].number <= 65535)) {
        return reject(c, FWP_E_VALUE, NULL, "seq");
    }
    seq = (int32_t)nodes[node].number;
    if (count > (int)FWP_MAX_COMMANDS) return reject(c, FWP_E_VALUE, NULL, "commands");
    frame->kind = FWP_KIND_COMMANDS;
    frame->seq = (uint16_t)seq;
    frame->count = (uint8_t)count;
    for (item = 0; item < count; item++) {
        fwp_command *command = &frame->commands[item];
        int32_t robot_id = 0, vx = 0, vy = 0, omega = 0, kick_speed = 0, dribbler = 0;
        int kick = member(items[item], "kick");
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
            if (strcmp(strings + nodes[kick].text, KICKS[j]) == 0) command->kick = (uint8_t)j;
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
    int parsed = parse_document(line, &root);
    if (parsed == 1) return reject(c, FWP_E_JSON, NULL, NULL);
    if (parsed == 2) return reject(c, FWP_E_JSON, NULL, json_field);
    if (nodes[root].type == J_OBJECT && member(root, "telemetry") >= 0) return telemetry_from_json(root, frame, c);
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
        int hi = hex_digit(text[i]), lo = hex_digit(text[i + 1]);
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
                ok = hex_digit(token[i]) >= 0;
                id = id * 16u + (unsigned)hex_digit(token[i]);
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
