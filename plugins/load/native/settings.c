// vibro.dem: the instance's settings, read against the table generated from
// plugins/load/engine_schema.py (kSettings: key, kind, unit, default, range, choices, doc). A
// value that is not given takes the schema's default; one out of its range is refused with a
// warning naming the instance, the key, the value and what it must be.
#define VIBRO_SCHEMA_TABLES  // the tables are defined here, once
#include <stdarg.h>

#include "dem.h"

static const char* raw(const mjModel* m, int instance, int id) {
  const char* value = mj_getPluginConfig(m, instance, kSettings[id].key);
  return value ? value : "";
}

const char* setting_text(const mjModel* m, int instance, int id) { return raw(m, instance, id); }

void setting_warning(const mjModel* m, int instance, const char* format, ...) {
  char text[900];
  va_list args;
  va_start(args, format);
  vsnprintf(text, sizeof(text), format, args);
  va_end(args);
  const char* name = mj_id2name(m, mjOBJ_PLUGIN, instance);
  if (name && name[0]) {
    mju_warning("%s: instance %s: %s", PLUGIN_NAME, name, text);
  } else {
    mju_warning("%s: instance %d: %s", PLUGIN_NAME, instance, text);
  }
}

// the warning for a value the setting does not take: -1
static int refuse(const mjModel* m, int instance, int id, const char* value) {
  const Setting* t = kSettings + id;
  int unit = strcmp(t->unit, "-") != 0;
  setting_warning(m, instance, "config %s=%s %s%s%s%s (%s)", t->key, value[0] ? value : "(not given)", t->range,
                  unit ? " [" : "", unit ? t->unit : "", unit ? "]" : "", t->doc);
  return -1;
}

// a number within the setting's range (NaN, not a number, is in none)
static int in_range(const Setting* t, double v) {
  if (t->has_minimum && !(t->minimum_exclusive ? v > t->minimum : v >= t->minimum)) return 0;
  if (t->has_maximum && !(t->maximum_exclusive ? v < t->maximum : v <= t->maximum)) return 0;
  return v == v;
}

// the number given (NaN: not a number), or the default: the schema's, or another setting's
// value times a factor (NaN: none); -1 when that other setting is refused
static int number(const mjModel* m, int instance, int id, double* out) {
  const Setting* t = kSettings + id;
  const char* text = raw(m, instance, id);
  if (text[0]) {
    char* end;
    double v = strtod(text, &end);
    *out = end == text ? NAN : v;
    return 0;
  }
  if (t->default_from >= 0) {
    double base;
    if (setting_double(m, instance, t->default_from, &base)) return -1;
    *out = t->default_factor == 1 ? base : t->default_factor * base;
    return 0;
  }
  *out = t->has_default ? t->dflt[0] : NAN;
  return 0;
}

int setting_double(const mjModel* m, int instance, int id, double* out) {
  double v;
  if (number(m, instance, id, &v)) return -1;
  if (!in_range(kSettings + id, v)) return refuse(m, instance, id, raw(m, instance, id));
  *out = v;
  return 0;
}

int setting_int(const mjModel* m, int instance, int id, int* out) {
  double v;
  if (number(m, instance, id, &v)) return -1;
  if (!in_range(kSettings + id, v) || v != floor(v)) return refuse(m, instance, id, raw(m, instance, id));
  *out = (int)v;
  return 0;
}

// the number of the choice given (0, the first, by default)
int setting_choice(const mjModel* m, int instance, int id, int* out) {
  const Setting* t = kSettings + id;
  const char* text = raw(m, instance, id);
  if (!text[0]) {
    *out = 0;
    return 0;
  }
  for (int c = 0; c < t->nchoice; c++) {
    if (!strcmp(text, t->choices[c])) {
      *out = c;
      return 0;
    }
  }
  return refuse(m, instance, id, text);
}

// a vector's `size` numbers into out (its default there first, where it has one); returns how
// many were read (0: not given)
int setting_vector(const mjModel* m, int instance, int id, double* out) {
  const Setting* t = kSettings + id;
  const char* text = raw(m, instance, id);
  if (t->has_default) memcpy(out, t->dflt, sizeof(double) * t->size);
  if (!text[0]) return 0;
  const char* at = text;
  for (int i = 0; i < t->size; i++) {
    char* end;
    out[i] = strtod(at, &end);
    if (end == at || !in_range(t, out[i])) return refuse(m, instance, id, text);
    at = end;
  }
  return t->size;
}
