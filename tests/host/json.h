/* A small JSON reader for the host: enough for sdfc's --uniforms file (objects, arrays, numbers,
 * strings, true, false, null), written for this test so that the host depends on nothing of sdfc's. */
#ifndef SDFC_TEST_HOST_JSON_H
#define SDFC_TEST_HOST_JSON_H

#include <stddef.h>

typedef enum { JSON_NULL, JSON_BOOL, JSON_NUMBER, JSON_STRING, JSON_ARRAY, JSON_OBJECT } json_type;

typedef struct json_value {
  json_type type;
  double number;               /* JSON_NUMBER; JSON_BOOL: 0 or 1 */
  char* string;                /* JSON_STRING */
  struct json_value* items;    /* JSON_ARRAY, JSON_OBJECT: `count` values */
  char** keys;                 /* JSON_OBJECT: the key of each item */
  size_t count;
} json_value;

/* Parses `text` into `out`; on failure returns 0 with a message (byte offset and what was expected)
 * in `error`. */
int json_parse(const char* text, json_value* out, char* error, size_t error_size);
void json_free(json_value* v);

/* The member `key` of an object, or NULL (also when `v` is no object). */
const json_value* json_get(const json_value* v, const char* key);
/* The number at `key`, or `fallback` when it is missing or no number. */
double json_number(const json_value* v, const char* key, double fallback);
/* The string at `key`, or "" when it is missing or no string. */
const char* json_string(const json_value* v, const char* key);

#endif
