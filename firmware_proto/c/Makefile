# The reference C codec: build/libfwproto.a (the codec a firmware links) and build/fwproto (the cross-check filter).
CC      ?= cc
CFLAGS  ?= -O2
CFLAGS  += -std=c99 -Wall -Wextra -Werror -pedantic -ffp-contract=off
BUILD   := build

.PHONY: all clean

all: $(BUILD)/fwproto $(BUILD)/libfwproto.a

$(BUILD):
	mkdir -p $(BUILD)

$(BUILD)/%.o: %.c fwproto.h fwproto_si.h | $(BUILD)
	$(CC) $(CFLAGS) -c $< -o $@

$(BUILD)/libfwproto.a: $(BUILD)/fwproto.o $(BUILD)/fwproto_si.o
	$(AR) rcs $@ $^

$(BUILD)/fwproto: $(BUILD)/main.o $(BUILD)/libfwproto.a
	$(CC) $(CFLAGS) $^ -o $@ -lm

clean:
	rm -rf $(BUILD)
