/* The JSON reader behind fwproto (see jsonread.h). */
#include "jsonread.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define MAX_NODES 4096
#define MAX_DEPTH 512 /* deeper nesting is rejected as json */
#define MAX_INT_DIGITS 4300

static jnode nodes[MAX_NODES];
static int node_count;
static char strings[JR_MAX_TEXT + 16];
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

int jr_hex_digit(char c) {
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
                int d = jr_hex_digit(cursor[i]);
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
    size_t digits;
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
    digits = (size_t)(cursor - start) - (*start == '-' ? 1u : 0u);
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
    if (integer && digits > MAX_INT_DIGITS) {
        return 0; /* Python's json refuses integers this long (int_max_str_digits) */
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

int jr_parse(const char *text, int *root, const char **repeated) {
    node_count = 0;
    strings_used = 0;
    json_failed = 0;
    json_duplicate = 0;
    cursor = text;
    *root = parse_value(0);
    *repeated = json_field;
    if (json_failed) return json_failed;
    skip_ws();
    return *cursor == '\0' ? 0 : 1;
}

int jr_member(int object, const char *key) {
    int child;
    for (child = nodes[object].first; child >= 0; child = nodes[child].next) {
        if (strcmp(strings + nodes[child].key, key) == 0) return child;
    }
    return -1;
}

const jnode *jr_node(int index) {
    return &nodes[index];
}

const char *jr_text(size_t offset) {
    return strings + offset;
}
