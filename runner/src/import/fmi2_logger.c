/* FMI 2's logger is variadic, which Rust cannot define: this shim formats the FMU's message
 * with vsnprintf and passes the finished text to the runner's Rust sink. */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>

typedef void (*runner_sink)(void *env, const char *instance, int status, const char *category,
                            const char *message);

struct runner_log_env {
    runner_sink sink;
    void *rust;
};

void runner_fmi2_logger(void *env, const char *instance_name, int status, const char *category,
                        const char *format, ...) {
    char small[1024];
    va_list args;
    va_start(args, format);
    int needed = vsnprintf(small, sizeof small, format ? format : "", args);
    va_end(args);
    const struct runner_log_env *e = (const struct runner_log_env *)env;
    if (!e || !e->sink) {
        return;
    }
    if (needed < 0 || (size_t)needed < sizeof small) {
        e->sink(e->rust, instance_name, status, category, needed < 0 ? "(unformattable message)" : small);
        return;
    }
    char *big = malloc((size_t)needed + 1);
    if (!big) {
        e->sink(e->rust, instance_name, status, category, small);
        return;
    }
    va_start(args, format);
    vsnprintf(big, (size_t)needed + 1, format, args);
    va_end(args);
    e->sink(e->rust, instance_name, status, category, big);
    free(big);
}
