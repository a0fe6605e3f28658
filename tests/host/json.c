#include "json.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct {
  const char* at;
  const char* start;
  char* error;
  size_t error_size;
  int depth;
} parser;

static int fail(parser* p, const char* what) {
  if (p->error && p->error_size) snprintf(p->error, p->error_size, "at byte %ld: %s", (long)(p->at - p->start), what);
  return 0;
}

static void skip_space(parser* p) {
  while (*p->at == ' ' || *p->at == '\t' || *p->at == '\n' || *p->at == '\r') ++p->at;
}

static int parse_value(parser* p, json_value* out);

static int parse_string(parser* p, char** out) {
  /* p->at is on the opening quote; the result is never longer than the source up to the closing one. */
  const char* s = ++p->at;
  size_t n = 0, length = 0;
  while (s[length] != '\0' && s[length] != '"') length += s[length] == '\\' && s[length + 1] != '\0' ? 2 : 1;
  char* buf = malloc(length + 1);
  if (!buf) return fail(p, "out of memory");
  while (*s != '"') {
    if (*s == '\0' || (unsigned char)*s < 0x20) {
      free(buf);
      p->at = s;
      return fail(p, "unterminated string");
    }
    if (*s != '\\') {
      buf[n++] = *s++;
      continue;
    }
    ++s;
    switch (*s) {
      case '"': case '\\': case '/': buf[n++] = *s; break;
      case 'b': buf[n++] = '\b'; break;
      case 'f': buf[n++] = '\f'; break;
      case 'n': buf[n++] = '\n'; break;
      case 'r': buf[n++] = '\r'; break;
      case 't': buf[n++] = '\t'; break;
      case 'u': {
        /* Names and rules in the uniforms JSON are ASCII; anything else becomes '?'. */
        unsigned code = 0;
        for (int i = 1; i <= 4; ++i) {
          char c = s[i];
          unsigned d = c >= '0' && c <= '9' ? (unsigned)(c - '0')
                       : c >= 'a' && c <= 'f' ? (unsigned)(c - 'a' + 10)
                       : c >= 'A' && c <= 'F' ? (unsigned)(c - 'A' + 10) : 16u;
          if (d == 16u) {
            free(buf);
            p->at = s;
            return fail(p, "bad \\u escape");
          }
          code = code * 16 + d;
        }
        buf[n++] = code < 0x80 ? (char)code : '?';
        s += 4;
        break;
      }
      default:
        free(buf);
        p->at = s;
        return fail(p, "bad escape in string");
    }
    ++s;
  }
  buf[n] = '\0';
  p->at = s + 1;
  *out = buf;
  return 1;
}

static int push(json_value* v, size_t* capacity, char* key) {
  if (v->count == *capacity) {
    size_t grown = *capacity ? 2 * *capacity : 8;
    json_value* items = realloc(v->items, grown * sizeof *items);
    if (!items) return 0;
    v->items = items;
    if (v->type == JSON_OBJECT) {
      char** keys = realloc(v->keys, grown * sizeof *keys);
      if (!keys) return 0;
      v->keys = keys;
    }
    *capacity = grown;
  }
  memset(&v->items[v->count], 0, sizeof v->items[0]);
  if (v->type == JSON_OBJECT) v->keys[v->count] = key;
  ++v->count;
  return 1;
}

static int parse_container(parser* p, json_value* out, char close) {
  size_t capacity = 0;
  out->type = close == ']' ? JSON_ARRAY : JSON_OBJECT;
  if (++p->depth > 64) return fail(p, "nested too deeply");
  ++p->at;
  skip_space(p);
  if (*p->at == close) {
    ++p->at;
    --p->depth;
    return 1;
  }
  for (;;) {
    char* key = NULL;
    skip_space(p);
    if (out->type == JSON_OBJECT) {
      if (*p->at != '"') return fail(p, "expected a key string");
      if (!parse_string(p, &key)) return 0;
      skip_space(p);
      if (*p->at != ':') {
        free(key);
        return fail(p, "expected ':'");
      }
      ++p->at;
    }
    if (!push(out, &capacity, key)) {
      free(key);
      return fail(p, "out of memory");
    }
    if (!parse_value(p, &out->items[out->count - 1])) return 0;
    skip_space(p);
    if (*p->at == ',') {
      ++p->at;
      continue;
    }
    if (*p->at == close) {
      ++p->at;
      --p->depth;
      return 1;
    }
    return fail(p, close == ']' ? "expected ',' or ']'" : "expected ',' or '}'");
  }
}

static int parse_value(parser* p, json_value* out) {
  skip_space(p);
  memset(out, 0, sizeof *out);
  char c = *p->at;
  if (c == '{') return parse_container(p, out, '}');
  if (c == '[') return parse_container(p, out, ']');
  if (c == '"') {
    out->type = JSON_STRING;
    return parse_string(p, &out->string);
  }
  if (strncmp(p->at, "true", 4) == 0 || strncmp(p->at, "false", 5) == 0) {
    out->type = JSON_BOOL;
    out->number = c == 't';
    p->at += c == 't' ? 4 : 5;
    return 1;
  }
  if (strncmp(p->at, "null", 4) == 0) {
    out->type = JSON_NULL;
    p->at += 4;
    return 1;
  }
  if (c == '-' || (c >= '0' && c <= '9')) {
    char* end = NULL;
    out->type = JSON_NUMBER;
    out->number = strtod(p->at, &end);
    p->at = end;
    return 1;
  }
  return fail(p, "expected a value");
}

int json_parse(const char* text, json_value* out, char* error, size_t error_size) {
  parser p = {text, text, error, error_size, 0};
  if (!parse_value(&p, out)) {
    json_free(out);
    return 0;
  }
  skip_space(&p);
  if (*p.at != '\0') {
    json_free(out);
    return fail(&p, "text after the value");
  }
  return 1;
}

void json_free(json_value* v) {
  for (size_t i = 0; i < v->count; ++i) {
    json_free(&v->items[i]);
    if (v->keys) free(v->keys[i]);
  }
  free(v->items);
  free(v->keys);
  free(v->string);
  memset(v, 0, sizeof *v);
}

const json_value* json_get(const json_value* v, const char* key) {
  if (!v || v->type != JSON_OBJECT) return NULL;
  for (size_t i = 0; i < v->count; ++i)
    if (strcmp(v->keys[i], key) == 0) return &v->items[i];
  return NULL;
}

double json_number(const json_value* v, const char* key, double fallback) {
  const json_value* m = json_get(v, key);
  return m && (m->type == JSON_NUMBER || m->type == JSON_BOOL) ? m->number : fallback;
}

const char* json_string(const json_value* v, const char* key) {
  const json_value* m = json_get(v, key);
  return m && m->type == JSON_STRING ? m->string : "";
}
