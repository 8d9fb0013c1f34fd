/* The variadic fmi2CallbackLogger of the fmi2-host crate.
 *
 * Formats the FMU's printf-style message with vsnprintf and hands the result to the Rust
 * function fmi2_host_log, which finds the instance's log sink through `env`. */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>

extern void fmi2_host_log(void *env, const char *instance, int status, const char *category,
                          const char *message);

void fmi2_host_logger_shim(void *env, const char *instance, int status, const char *category,
                           const char *fmt, ...) {
    char buf[1024];
    va_list ap, ap2;
    int n;
    va_start(ap, fmt);
    va_copy(ap2, ap);
    n = vsnprintf(buf, sizeof buf, fmt ? fmt : "", ap);
    va_end(ap);
    if (n >= (int)sizeof buf) {
        char *big = (char *)malloc((size_t)n + 1);
        if (big) {
            vsnprintf(big, (size_t)n + 1, fmt, ap2);
            va_end(ap2);
            fmi2_host_log(env, instance, status, category, big);
            free(big);
            return;
        }
    }
    va_end(ap2);
    fmi2_host_log(env, instance, status, category, n < 0 ? "(unformattable log message)" : buf);
}
