/*
 * The differential-test harness for generated C: runs one generated machine on an input
 * script (CSV) and a draw sequence and prints the JSON Lines `fsm-engine run --format jsonl`
 * prints, byte for byte.
 *
 * Include it once per machine, after the machine's generated .c and after defining
 *   FSM                                the machine's identifier prefix,
 *   H(harness_set_input)(in, k, v)     sets input k of an inputs struct to logical value v,
 *   H(harness_number)(k)               whether input k is a number input (S17),
 *   H(harness_set_number)(in, k, num)  sets number input k from a number read as run reads
 *                                      it; 0, or nonzero when it is outside the input's range,
 *   H(harness_latched)(k)              whether input k is latched (S18),
 *   H(harness_get_output)(m, k)        reads output k of a machine as a value index.
 * It defines `int <FSM>_harness(const char *csv, long ticks, const char *rng)`. Included
 * without FSM defined, it declares only the common part (h_number, which the glue uses). The test
 * (tests/generate_tools.py) writes that glue and a main() that picks the machine.
 *
 * The CSV reader handles what the tests write: a header with t and input names, unquoted
 * cells, times in seconds with at most three decimals. A number cell is read as run reads it
 * (S17: `-?[0-9]{1,20}(\.[0-9]{1,20})?`, an integer without a point, else the nearest double)
 * and printed as Python's json prints it (an int as is, a float as repr: shortest digits).
 * The whole script is checked before tick 0, as run does (a bad cell: exit 2, nothing out). rng is "disabled" or "sequence:a,b,c"
 * (cycled, one value per draw, like --rng sequence:...).
 */
#ifndef HARNESS_COMMON_INCLUDED
#define HARNESS_COMMON_INCLUDED
#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define H_MAX_CELLS 64
#define H_MAX_ROWS 4096
#define H_MAX_SEQUENCE 256

static void h_json_string(const char *text)
{
    const unsigned char *p = (const unsigned char *)text;
    putchar('"');
    for (; *p; p++) {
        switch (*p) {
        case '"': fputs("\\\"", stdout); break;
        case '\\': fputs("\\\\", stdout); break;
        case '\n': fputs("\\n", stdout); break;
        case '\r': fputs("\\r", stdout); break;
        case '\t': fputs("\\t", stdout); break;
        case '\b': fputs("\\b", stdout); break;
        case '\f': fputs("\\f", stdout); break;
        default:
            if (*p < 0x20) printf("\\u%04x", *p); else putchar(*p);
        }
    }
    putchar('"');
}

/* Milliseconds as Python prints ms / 1000: 0.0, 0.1, 2.25, 12.0. */
static void h_seconds(unsigned long long ms)
{
    unsigned long long frac = ms % 1000u;
    printf("%llu.", ms / 1000u);
    if (frac == 0) {
        putchar('0');
    } else {
        char digits[4];
        int end = 3;
        snprintf(digits, sizeof digits, "%03llu", frac);
        while (end > 1 && digits[end - 1] == '0') end--;
        digits[end] = '\0';
        fputs(digits, stdout);
    }
}

static char *h_strip(char *text)
{
    char *end;
    while (*text == ' ' || *text == '\t') text++;
    end = text + strlen(text);
    while (end > text && (end[-1] == ' ' || end[-1] == '\t' || end[-1] == '\r')) *--end = '\0';
    return text;
}

static int h_split(char *line, char **cells)
{
    int count = 0;
    char *start = line;
    for (;;) {
        char *comma = strchr(start, ',');
        if (count == H_MAX_CELLS) return count;
        if (comma) *comma = '\0';
        cells[count++] = h_strip(start);
        if (!comma) return count;
        start = comma + 1;
    }
}

static long h_ms(const char *text)
{
    long ms = 0;
    int decimals = -1;
    for (; *text; text++) {
        if (*text == '.') { decimals = 0; continue; }
        ms = ms * 10 + (*text - '0');
        if (decimals >= 0) decimals++;
    }
    if (decimals < 0) decimals = 0;
    for (; decimals < 3; decimals++) ms *= 10;
    return ms;
}

/* A number input's reading: an int (Python int) or a float (Python float), as run reads it. */
typedef struct {
    int is_float;
    long long i;
    double d;
} h_number;

/* A cell as fsm_engine.providers.inputs.number_cell reads it: 0, or -1 for no number. */
static int h_number_cell(const char *text, h_number *out)
{
    const char *p = text;
    int digits = 0, decimals = -1;
    if (*p == '-') p++;
    for (; *p >= '0' && *p <= '9'; p++) digits++;
    if (*p == '.') {
        decimals = 0;
        for (p++; *p >= '0' && *p <= '9'; p++) decimals++;
    }
    if (*p || digits < 1 || digits > 20 || decimals == 0 || decimals > 20) return -1;
    out->is_float = decimals > 0;
    if (out->is_float) {
        out->d = strtod(text, NULL);  /* correctly rounded, like Python's float() */
        return 0;
    }
    errno = 0;
    out->i = strtoll(text, NULL, 10);
    return errno == ERANGE ? -1 : 0;  /* beyond 64 bits: outside every range C can hold */
}

/* A default as the generated table holds it (Python's str of an int or a float). */
static void h_number_default(const char *text, h_number *out)
{
    out->is_float = strpbrk(text, ".einf") != NULL;
    if (out->is_float) out->d = strtod(text, NULL); else out->i = strtoll(text, NULL, 10);
}

/* A float as Python's repr writes it (json.dumps does the same): the shortest digits that
 * read back as the same double, fixed notation for decimal exponents -4 < e <= 16 with at
 * least one digit after the point, else d.ddde+XX. (The shortest digits are found as the
 * first precision whose correctly rounded %e reads back; Python's algorithm can differ only
 * for a few powers of two, which the tests' decimal cells never are.) */
static void h_float(double d)
{
    char text[40], digits[24];
    int precision, count = 0, exponent, point;
    const char *p;
    if (d == 0) { fputs(signbit(d) ? "-0.0" : "0.0", stdout); return; }
    for (precision = 1; precision <= 17; precision++) {
        snprintf(text, sizeof text, "%.*e", precision - 1, d);
        if (strtod(text, NULL) == d) break;
    }
    p = text;
    if (*p == '-') { putchar('-'); p++; }
    for (; *p != 'e'; p++) if (*p != '.') digits[count++] = *p;
    while (count > 1 && digits[count - 1] == '0') count--;
    digits[count] = '\0';
    exponent = atoi(p + 1);
    point = exponent + 1;
    if (point > -4 && point <= 16) {
        if (point <= 0) {
            fputs("0.", stdout);
            for (; point < 0; point++) putchar('0');
            fputs(digits, stdout);
        } else if (point >= count) {
            fputs(digits, stdout);
            for (; point > count; point--) putchar('0');
            fputs(".0", stdout);
        } else {
            printf("%.*s.%s", point, digits, digits + point);
        }
    } else {
        putchar(digits[0]);
        if (count > 1) printf(".%s", digits + 1);
        printf("e%c%02d", exponent < 0 ? '-' : '+', exponent < 0 ? -exponent : exponent);
    }
}

static void h_print_number(const h_number *number)
{
    if (number->is_float) h_float(number->d); else printf("%lld", number->i);
}

typedef struct {
    char *cells[H_MAX_CELLS];
    int count;
    long ms;
} h_row;

typedef struct {
    char *text;
    h_row header;
    h_row rows[H_MAX_ROWS];
    int row_count;
    int t_column;
} h_script;

static int h_read_script(const char *path, h_script *script)
{
    FILE *file = fopen(path, "rb");
    long size;
    char *line;
    int header_done = 0;
    if (!file) return -1;
    fseek(file, 0, SEEK_END);
    size = ftell(file);
    fseek(file, 0, SEEK_SET);
    script->text = malloc((size_t)size + 1);
    if (fread(script->text, 1, (size_t)size, file) != (size_t)size) return -1;
    script->text[size] = '\0';
    fclose(file);
    script->row_count = 0;
    script->t_column = -1;
    for (line = strtok(script->text, "\n"); line; line = strtok(NULL, "\n")) {
        h_row *row = header_done ? &script->rows[script->row_count] : &script->header;
        int k, blank = 1;
        row->count = h_split(line, row->cells);
        for (k = 0; k < row->count; k++) if (row->cells[k][0]) blank = 0;
        if (blank) continue;
        if (!header_done) {
            for (k = 0; k < row->count; k++) if (strcmp(row->cells[k], "t") == 0) script->t_column = k;
            header_done = 1;
            continue;
        }
        row->ms = h_ms(row->cells[script->t_column]);
        script->row_count++;
    }
    return script->t_column < 0 ? -1 : 0;
}

typedef struct {
    char *items[H_MAX_SEQUENCE];
    int count;
    int next;
    int disabled;
    /* This tick's draws, in draw order. */
    int32_t sources[H_MAX_CELLS];
    int32_t values[H_MAX_CELLS];
    int drawn;
} h_rng;

static int h_is_int(const char *text)
{
    if (*text == '-') text++;
    if (!*text) return 0;
    for (; *text; text++) if (*text < '0' || *text > '9') return 0;
    return 1;
}

static void h_read_rng(const char *spec, h_rng *rng)
{
    rng->count = rng->next = rng->drawn = 0;
    rng->disabled = strcmp(spec, "disabled") == 0;
    if (!rng->disabled) {
        char *copy = malloc(strlen(spec) + 1);
        char *item;
        strcpy(copy, strchr(spec, ':') + 1);
        for (item = strtok(copy, ","); item && rng->count < H_MAX_SEQUENCE; item = strtok(NULL, ","))
            rng->items[rng->count++] = h_strip(item);
    }
}
#endif /* HARNESS_COMMON_INCLUDED */

#ifdef FSM

#define H_CAT(a, b) a##_##b
#define H_NAME(a, b) H_CAT(a, b)
#define H(x) H_NAME(FSM, x)

static int32_t H(harness_draw)(void *ctx, int32_t source)
{
    h_rng *rng = ctx;
    int32_t value = -1;
    if (rng->disabled) {
        value = H(draw_disabled)(NULL, source);
    } else {
        const char *item = rng->items[rng->next];
        int32_t k;
        rng->next = (rng->next + 1) % rng->count;
        for (k = 0; k < (int32_t)H(random_value_counts)[source]; k++) {
            const H(value) *candidate = &H(random_values)[source][k];
            if (strcmp(candidate->text, item) == 0 && (candidate->is_number != 0) == (h_is_int(item) != 0))
                value = k;
        }
    }
    if (value >= 0) {
        rng->sources[rng->drawn] = source;
        rng->values[rng->drawn] = value;
        rng->drawn++;
    }
    return value;
}

static void H(harness_print)(const H(machine) *m, unsigned long long tick, const int32_t *raw,
                             const h_number *numbers, const h_rng *rng)
{
    int k;
    printf("{\"tick\":%llu,\"t\":", tick);
    h_seconds(tick * H(TICK_MS));
    fputs(",\"state\":", stdout);
    h_json_string(H(names_states)[m->state]);
    fputs(",\"time_in_state\":", stdout);
    h_seconds((unsigned long long)m->time_in_state_ms);
    fputs(",\"outputs\":{", stdout);
    for (k = 0; k < H(OUTPUT_COUNT); k++) {
        if (k) putchar(',');
        h_json_string(H(names_outputs)[k]);
        putchar(':');
        h_json_string(H(names_output_values)[k][H(harness_get_output)(m, k)]);
    }
    fputs("},\"inputs\":{", stdout);
    for (k = 0; k < H(INPUT_COUNT); k++) {
        const H(value) *value = H(harness_number)(k) ? NULL : &H(input_raw_values)[k][raw[k]];
        if (k) putchar(',');
        h_json_string(H(names_inputs)[k]);
        putchar(':');
        if (!value) h_print_number(&numbers[k]);
        else if (value->is_number) fputs(value->text, stdout);
        else h_json_string(value->text);
    }
    if (H(harness_variable_count)() > 0) {  /* S24: only a machine with variables */
        fputs("},\"variables\":{", stdout);
        for (k = 0; k < H(harness_variable_count)(); k++) {
            if (k) putchar(',');
            h_json_string(H(harness_variable_name)(k));
            printf(":%lld", (long long)H(harness_get_variable)(m, k));
        }
    }
    fputs("},\"draws\":{", stdout);
    for (k = 0; k < rng->drawn; k++) {
        const H(value) *value = &H(random_values)[rng->sources[k]][rng->values[k]];
        if (k) putchar(',');
        h_json_string(H(names_random)[rng->sources[k]]);
        putchar(':');
        if (value->is_number) fputs(value->text, stdout); else h_json_string(value->text);
    }
    fputs("},\"fired\":", stdout);
    if (m->fired < 0) {
        fputs("null", stdout);
    } else {
        const H(transition) *t = &H(transitions)[m->fired];
        printf("{\"index\":%ld,\"from\":", (long)m->fired);
        h_json_string(H(names_states)[t->from]);
        fputs(",\"to\":", stdout);
        h_json_string(H(names_states)[t->to]);
        fputs(",\"guard\":", stdout);
        h_json_string(t->guard);
        putchar('}');
    }
    if (H(final_states)[m->state]) fputs(",\"final\":true", stdout);
    fputs("}\n", stdout);
}

/* Raw value index of a cell of table input k (or -1); for a number input 0 and *number. */
static int32_t H(harness_cell)(int k, const char *cell, h_number *number, H(inputs) *check)
{
    int32_t r;
    if (H(harness_number)(k)) {
        if (h_number_cell(cell, number) != 0 || H(harness_set_number)(check, k, number) != 0)
            return -1;
        return 0;
    }
    for (r = 0; r < (int32_t)H(input_raw_counts)[k]; r++)
        if (strcmp(H(input_raw_values)[k][r].text, cell) == 0) return r;
    return -1;
}

int H(harness)(const char *csv, long ticks, const char *spec)
{
    static h_script script;
    static h_rng rng;
    int32_t raw[H(INPUT_COUNT) + 1];
    int32_t read[H(INPUT_COUNT) + 1];
    h_number numbers[H(INPUT_COUNT) + 1];
    int column_input[H_MAX_CELLS];
    H(machine) m;
    H(inputs) in;
    int k, c, r, status, next_row = 0;
    long tick;
    memset(&in, 0, sizeof in);
    memset(numbers, 0, sizeof numbers);
    if (h_read_script(csv, &script) != 0) { fprintf(stderr, "cannot read %s\n", csv); return 2; }
    h_read_rng(spec, &rng);
    for (c = 0; c < script.header.count; c++) {
        column_input[c] = -1;
        for (k = 0; k < H(INPUT_COUNT); k++)
            if (strcmp(script.header.cells[c], H(names_inputs)[k]) == 0) column_input[c] = k;
    }
    /* As run does: every cell is checked before tick 0 (E518, exit 2, no output). */
    for (r = 0; r < script.row_count; r++) {
        h_row *row = &script.rows[r];
        for (c = 0; c < row->count && c < script.header.count; c++) {
            h_number number;
            k = column_input[c];
            if (k < 0 || !row->cells[c][0]) continue;
            if (H(harness_cell)(k, row->cells[c], &number, &in) < 0) {
                fprintf(stderr, "E518 bad cell %s\n", row->cells[c]);
                return 2;
            }
        }
    }
    for (k = 0; k < H(INPUT_COUNT); k++) {
        if (H(harness_number)(k)) {
            h_number_default(H(input_defaults)[k].text, &numbers[k]);
            raw[k] = 0;
            continue;
        }
        for (r = 0; r < (int32_t)H(input_raw_counts)[k]; r++)
            if (strcmp(H(input_raw_values)[k][r].text, H(input_defaults)[k].text) == 0
                && H(input_raw_values)[k][r].is_number == H(input_defaults)[k].is_number) break;
        raw[k] = r;
    }
    H(init)(&m);
    H(harness_print)(&m, 0, raw, numbers, &rng);
    for (tick = 1; tick <= ticks && !H(final_states)[m.state]; tick++) {
        long now = tick * (long)H(TICK_MS);
        /* S18: a latched input's last true reading since the last tick (as ScriptedInputs) */
        int32_t seen[H(INPUT_COUNT) + 1];
        for (k = 0; k < H(INPUT_COUNT); k++) seen[k] = -1;
        while (next_row < script.row_count && script.rows[next_row].ms <= now) {
            h_row *row = &script.rows[next_row++];
            for (c = 0; c < row->count && c < script.header.count; c++) {
                k = column_input[c];
                if (k < 0 || !row->cells[c][0]) continue;
                raw[k] = H(harness_cell)(k, row->cells[c], &numbers[k], &in);
                if (H(harness_latched)(k) && H(input_raw_values)[k][raw[k]].value)
                    seen[k] = raw[k];
            }
        }
        for (k = 0; k < H(INPUT_COUNT); k++) read[k] = seen[k] >= 0 ? seen[k] : raw[k];
        for (k = 0; k < H(INPUT_COUNT); k++) {
            if (H(harness_number)(k)) H(harness_set_number)(&in, k, &numbers[k]);
            else H(harness_set_input)(&in, k, H(input_raw_values)[k][read[k]].value);
        }
        rng.drawn = 0;
        status = (int)H(step)(&m, &in, H(harness_draw), &rng);
        if (status != (int)H(OK)) {
            H(harness_failed)(&m, status, tick);  /* the message run prints (E521, S22) */
            return 3;
        }
        H(harness_print)(&m, (unsigned long long)tick, read, numbers, &rng);
    }
    return 0;
}

#undef H
#endif /* FSM */
