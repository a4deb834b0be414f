# The reference C codec: build/libfwproto.a (the codec a firmware links) and build/fwproto (the cross-check filter).
CC      ?= cc
CFLAGS  ?= -O2
CFLAGS  += -std=c99 -Wall -Wextra -Werror -pedantic -ffp-contract=off
BUILD   := build

.PHONY: all sanitize clean

all: $(BUILD)/fwproto $(BUILD)/libfwproto.a

$(BUILD):
	mkdir -p $(BUILD)

$(BUILD)/%.o: %.c fwproto.h fwproto_si.h jsonread.h | $(BUILD)
	$(CC) $(CFLAGS) -c $< -o $@

$(BUILD)/libfwproto.a: $(BUILD)/fwproto.o $(BUILD)/fwproto_si.o
	$(AR) rcs $@ $^

$(BUILD)/fwproto: $(BUILD)/main.o $(BUILD)/jsonread.o $(BUILD)/libfwproto.a
	$(CC) $(CFLAGS) $^ -o $@ -lm

# The cross-check filter under AddressSanitizer and UBSan (the slow test suite runs the fuzz through it).
sanitize: $(BUILD)/fwproto-sanitized

$(BUILD)/fwproto-sanitized: main.c jsonread.c fwproto.c fwproto_si.c fwproto.h fwproto_si.h jsonread.h | $(BUILD)
	$(CC) -std=c99 -Wall -Wextra -Werror -pedantic -ffp-contract=off -g -O1 \
		-fsanitize=address,undefined -fno-sanitize-recover=all main.c jsonread.c fwproto.c fwproto_si.c -o $@ -lm

clean:
	rm -rf $(BUILD)
