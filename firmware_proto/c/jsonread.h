/*
 * A minimal JSON reader for fwproto's frame format: the whole line is parsed into a fixed pool of nodes
 * (no malloc), with Python's json module's rules (strict strings, NaN/Infinity literals, repeated keys
 * reported when their object closes), so that both cross-check programs reject the same lines.
 */
#ifndef JSONREAD_H
#define JSONREAD_H

#include <stddef.h>

#define JR_MAX_TEXT (1u << 20)

typedef enum { J_NULL, J_FALSE, J_TRUE, J_NUMBER, J_STRING, J_ARRAY, J_OBJECT } jtype;

typedef struct {
    jtype type;
    double number;
    int integer; /* a JSON number without fraction or exponent */
    size_t text; /* J_STRING: offset of the value (jr_text) */
    size_t key;  /* object members: offset of the key (jr_text) */
    int first;   /* arrays, objects: first child, or -1 */
    int next;    /* next sibling, or -1 */
} jnode;

/* 0: parsed (*root is the document); 1: not JSON; 2: a repeated key, named by *repeated. */
int jr_parse(const char *text, int *root, const char **repeated);
const jnode *jr_node(int index);
const char *jr_text(size_t offset);
/* The member `key` of an object node, or -1. */
int jr_member(int object, const char *key);
int jr_hex_digit(char c);

#endif
