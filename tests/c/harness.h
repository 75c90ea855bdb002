/*
 * The differential-test harness for generated C: runs one generated machine on an input
 * script (CSV) and a draw sequence and prints the JSON Lines `fsm-engine run --format jsonl`
 * prints, byte for byte.
 *
 * Include it once per machine, after the machine's generated .c and after defining
 *   FSM                      the machine's identifier prefix,
 *   FSM_set_input(in, k, v)  sets input k of an inputs struct to logical value v,
 *   H(harness_get_output)(m, k)     reads output k of a machine as a value index.
 * It defines `int <FSM>_harness(const char *csv, long ticks, const char *rng)`. The test
 * (tests/generate_tools.py) writes that glue and a main() that picks the machine.
 *
 * The CSV reader handles what the tests write: a header with t and input names, unquoted
 * cells, times in seconds with at most three decimals. rng is "disabled" or "sequence:a,b,c"
 * (cycled, one value per draw, like --rng sequence:...).
 */
#ifndef HARNESS_COMMON_INCLUDED
#define HARNESS_COMMON_INCLUDED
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

static void H(harness_print)(const H(machine) *m, unsigned long long tick, const int32_t *raw, const h_rng *rng)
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
        const H(value) *value = &H(input_raw_values)[k][raw[k]];
        if (k) putchar(',');
        h_json_string(H(names_inputs)[k]);
        putchar(':');
        if (value->is_number) fputs(value->text, stdout); else h_json_string(value->text);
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

int H(harness)(const char *csv, long ticks, const char *spec)
{
    static h_script script;
    static h_rng rng;
    int32_t raw[H(INPUT_COUNT) + 1];
    int32_t read[H(INPUT_COUNT) + 1];
    int column_input[H_MAX_CELLS];
    H(machine) m;
    H(inputs) in;
    int k, c, next_row = 0;
    long tick;
    memset(&in, 0, sizeof in);
    if (h_read_script(csv, &script) != 0) { fprintf(stderr, "cannot read %s\n", csv); return 2; }
    h_read_rng(spec, &rng);
    for (c = 0; c < script.header.count; c++) {
        column_input[c] = -1;
        for (k = 0; k < H(INPUT_COUNT); k++)
            if (strcmp(script.header.cells[c], H(names_inputs)[k]) == 0) column_input[c] = k;
    }
    for (k = 0; k < H(INPUT_COUNT); k++) {
        int32_t r;
        for (r = 0; r < (int32_t)H(input_raw_counts)[k]; r++)
            if (strcmp(H(input_raw_values)[k][r].text, H(input_defaults)[k].text) == 0
                && H(input_raw_values)[k][r].is_number == H(input_defaults)[k].is_number) break;
        raw[k] = r;
    }
    H(init)(&m);
    H(harness_print)(&m, 0, raw, &rng);
    for (tick = 1; tick <= ticks && !H(final_states)[m.state]; tick++) {
        long now = tick * (long)H(TICK_MS);
        int32_t seen[H(INPUT_COUNT) + 1];  /* S18: a latched input's true reading since the last tick */
        for (k = 0; k < H(INPUT_COUNT); k++) seen[k] = -1;
        while (next_row < script.row_count && script.rows[next_row].ms <= now) {
            h_row *row = &script.rows[next_row++];
            for (c = 0; c < row->count && c < script.header.count; c++) {
                int32_t r;
                k = column_input[c];
                if (k < 0 || !row->cells[c][0]) continue;
                for (r = 0; r < (int32_t)H(input_raw_counts)[k]; r++)
                    if (strcmp(H(input_raw_values)[k][r].text, row->cells[c]) == 0) break;
                if (r == (int32_t)H(input_raw_counts)[k]) { fprintf(stderr, "bad cell %s\n", row->cells[c]); return 2; }
                raw[k] = r;
                if (seen[k] < 0 && H(harness_latched)(k) && H(input_raw_values)[k][r].value) seen[k] = r;
            }
        }
        for (k = 0; k < H(INPUT_COUNT); k++) read[k] = seen[k] >= 0 ? seen[k] : raw[k];
        for (k = 0; k < H(INPUT_COUNT); k++) H(harness_set_input)(&in, k, H(input_raw_values)[k][read[k]].value);
        rng.drawn = 0;
        if (H(step)(&m, &in, H(harness_draw), &rng) != H(OK)) {
            fprintf(stderr, "fsm-engine: error: bad draw at tick %ld\n", tick);
            return 3;
        }
        H(harness_print)(&m, (unsigned long long)tick, read, &rng);
    }
    return 0;
}

#undef H
