/* The FMI 2.0 logger callback of the cosim master.
 *
 * fmi2CallbackLogger is a C variadic function, which stable Rust cannot
 * define. This shim formats the message with vsnprintf (so it is correct for
 * any FMU, whatever format it passes) and forwards the finished text to the
 * Rust sink `cosim_master_log_sink`, which never unwinds.
 */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>

typedef void *fmi2ComponentEnvironment;
typedef const char *fmi2String;
typedef int fmi2Status;

extern void cosim_master_log_sink(fmi2ComponentEnvironment env,
                                  fmi2String instance_name, fmi2Status status,
                                  fmi2String category, fmi2String message);

void cosim_master_fmi2_logger(fmi2ComponentEnvironment env,
                              fmi2String instance_name, fmi2Status status,
                              fmi2String category, fmi2String message, ...) {
  char small[512];
  va_list args;
  int needed;

  if (message == NULL) {
    cosim_master_log_sink(env, instance_name, status, category, "(null message)");
    return;
  }
  va_start(args, message);
  needed = vsnprintf(small, sizeof small, message, args);
  va_end(args);
  if (needed < 0) {
    /* The format could not be applied: show it raw. */
    cosim_master_log_sink(env, instance_name, status, category, message);
    return;
  }
  if ((size_t)needed < sizeof small) {
    cosim_master_log_sink(env, instance_name, status, category, small);
    return;
  }
  {
    char *big = malloc((size_t)needed + 1);
    if (big == NULL) {
      cosim_master_log_sink(env, instance_name, status, category, small);
      return;
    }
    va_start(args, message);
    vsnprintf(big, (size_t)needed + 1, message, args);
    va_end(args);
    cosim_master_log_sink(env, instance_name, status, category, big);
    free(big);
  }
}
