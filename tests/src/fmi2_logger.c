/* The FMI 2 logger is variadic, which Rust cannot define: this shim formats the message
 * and hands it to Rust, recording the format string so tests can check it was "%s". */
#include <stdarg.h>
#include <stdio.h>

typedef void (*host_sink)(void *env, int status, const char *category, const char *format,
                          const char *message);

struct host_env {
    host_sink sink;
    void *rust;
};

void host_fmi2_logger(void *env, const char *instance_name, int status, const char *category,
                      const char *format, ...) {
    char buffer[4096];
    va_list args;
    (void)instance_name;
    va_start(args, format);
    vsnprintf(buffer, sizeof buffer, format, args);
    va_end(args);
    struct host_env *e = (struct host_env *)env;
    if (e && e->sink) {
        e->sink(e->rust, status, category, format, buffer);
    }
}
