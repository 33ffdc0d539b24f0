/* SPDX-License-Identifier: MIT */
/* Host register shim for the PS test program: a model of the fuzzy core's AXI4-Lite block
 * whose answers come from a table the golden model wrote (env OFZ_SHIM_TABLE).
 *
 * Table: one line per input combination, '#' starts a comment; whitespace-separated
 * integers: OFZ_PS_N_INPUTS raw input words, then OFZ_PS_N_EXPECTED expected field values
 * (the order of vectors.h). On CTRL.START the shim reads the IN_* registers, looks the
 * inputs up and fills OUT_* / FLAGS from the row (outputs sign-extended to 32 bits, as the
 * RTL does), then sets STATUS.DONE. Inputs missing from the table give 0x7EADBEEF outputs.
 * Register offsets come from octofuzz_ps_binding.h / octofuzz_regs.h only. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "octofuzz_ps_binding.h"
#include "ofz_io.h"

#define SHIM_REG_WORDS 1024u /* 4 KiB register window */

typedef struct {
    int64_t in[OFZ_PS_N_INPUTS];
    int64_t out[OFZ_PS_N_EXPECTED];
} shim_row_t;

static uint32_t regs[SHIM_REG_WORDS];
static shim_row_t *table;
static size_t table_rows;

static int64_t sign_extend(uint32_t raw, uint32_t width, uint32_t is_signed)
{
    uint64_t v = width >= 32u ? raw : (raw & ((1u << width) - 1u));
    if (is_signed && width < 64u && ((v >> (width - 1u)) & 1u)) {
        return (int64_t)(v | ~((1ull << width) - 1u));
    }
    return (int64_t)v;
}

static int load_table(const char *path)
{
    FILE *f = fopen(path, "r");
    char line[4096];
    size_t cap = 0;
    unsigned long number = 0;
    if (f == NULL) {
        fprintf(stderr, "ofz shim: cannot open table %s\n", path);
        return -1;
    }
    while (fgets(line, sizeof line, f) != NULL) {
        char *p = line, *end;
        shim_row_t row;
        ++number;
        while (*p == ' ' || *p == '\t') {
            ++p;
        }
        if (*p == '#' || *p == '\n' || *p == '\0') {
            continue;
        }
        for (unsigned k = 0; k < OFZ_PS_N_INPUTS + OFZ_PS_N_EXPECTED; ++k) {
            long long v = strtoll(p, &end, 10);
            if (end == p) {
                fprintf(stderr, "ofz shim: %s:%lu: expected %u integers\n", path, number,
                        OFZ_PS_N_INPUTS + OFZ_PS_N_EXPECTED);
                fclose(f);
                return -1;
            }
            if (k < OFZ_PS_N_INPUTS) {
                row.in[k] = v;
            } else {
                row.out[k - OFZ_PS_N_INPUTS] = v;
            }
            p = end;
        }
        if (table_rows == cap) {
            shim_row_t *bigger;
            cap = cap ? 2u * cap : 1024u;
            bigger = realloc(table, cap * sizeof *table);
            if (bigger == NULL) {
                fclose(f);
                return -1;
            }
            table = bigger;
        }
        table[table_rows++] = row;
    }
    fclose(f);
    return 0;
}

static const shim_row_t *lookup(const int64_t *in)
{
    for (size_t r = 0; r < table_rows; ++r) {
        if (memcmp(table[r].in, in, sizeof table[r].in) == 0) {
            return &table[r];
        }
    }
    return NULL;
}

static void infer(void)
{
    int64_t in[OFZ_PS_N_INPUTS];
    const shim_row_t *row;
    for (unsigned k = 0; k < OFZ_PS_N_INPUTS; ++k) {
        const ofz_ps_in_t *f = &ofz_ps_inputs[k];
        in[k] = sign_extend(regs[f->offset / 4u], f->width, f->is_signed);
    }
    row = lookup(in);
    for (unsigned k = 0; k < OFZ_PS_N_EXPECTED; ++k) {
        const ofz_ps_out_t *f = &ofz_ps_expected[k];
        uint32_t *reg = &regs[f->offset / 4u];
        if (f->offset == OFZ_PS_FLAGS_OFFSET) {
            uint32_t bit = 1u << f->shift;
            *reg = (row != NULL && row->out[k]) ? (*reg | bit) : (*reg & ~bit);
        } else {
            *reg = row != NULL ? (uint32_t)row->out[k] : 0x7EADBEEFu;
        }
    }
    regs[OFZ_PS_STATUS_OFFSET / 4u] |= OFZ_PS_STATUS_DONE_MASK;
}

int ofz_io_init(void)
{
    const char *path = getenv("OFZ_SHIM_TABLE");
    if (path == NULL) {
        fprintf(stderr, "ofz shim: set OFZ_SHIM_TABLE to the golden model's table\n");
        return -1;
    }
    regs[OFZ_PS_MAGIC_OFFSET / 4u] = OFZ_PS_MAGIC_VALUE;
    regs[OFZ_PS_ID_OFFSET / 4u] = OFZ_PS_ID_VALUE;
    regs[OFZ_PS_INFO_OFFSET / 4u] = OFZ_PS_INFO_VALUE;
    return load_table(path);
}

void ofz_write32(uint32_t offset, uint32_t value)
{
    offset &= ~3u; /* word-address decode, as the RTL: any byte address reaches its word */
    if (offset / 4u >= SHIM_REG_WORDS) {
        return; /* unmapped: ignored, as in the RTL */
    }
    if (offset == OFZ_PS_CTRL_OFFSET) {
        if (value & OFZ_PS_CTRL_START_MASK) {
            regs[OFZ_PS_STATUS_OFFSET / 4u] &= ~OFZ_PS_STATUS_DONE_MASK;
            infer();
        }
        return;
    }
    if (offset == OFZ_PS_STATUS_OFFSET) {
        if (value & OFZ_PS_STATUS_DONE_MASK) {
            regs[offset / 4u] &= ~OFZ_PS_STATUS_DONE_MASK;
        }
        return;
    }
    for (unsigned k = 0; k < OFZ_PS_N_INPUTS; ++k) {
        if (ofz_ps_inputs[k].offset == offset) {
            regs[offset / 4u] = value;
        }
    }
}

uint32_t ofz_read32(uint32_t offset)
{
    offset &= ~3u; /* word-address decode, as the RTL */
    if (offset / 4u >= SHIM_REG_WORDS) {
        return 0u; /* unmapped: 0, as in the RTL */
    }
    return regs[offset / 4u];
}

void ofz_putc(char c)
{
    putchar(c);
}
