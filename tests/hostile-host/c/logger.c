/* The fmi2CallbackLogger of the hostile host.
 *
 * fmi2CallbackLogger is variadic, which stable Rust cannot define. This shim
 * applies the format with vsnprintf (whatever format the FMU passes) and
 * forwards the finished text to the Rust sink hostile_host_log_sink, which
 * never unwinds.
 */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>

typedef void *fmi2ComponentEnvironment;
typedef const char *fmi2String;
typedef int fmi2Status;

extern void hostile_host_log_sink(fmi2ComponentEnvironment env,
                                  fmi2String instance_name, fmi2Status status,
                                  fmi2String category, fmi2String message);

void hostile_host_logger(fmi2ComponentEnvironment env,
                         fmi2String instance_name, fmi2Status status,
                         fmi2String category, fmi2String message, ...) {
  char small[1024];
  va_list args;
  int needed;

  if (message == NULL) {
    hostile_host_log_sink(env, instance_name, status, category, "(null message)");
    return;
  }
  va_start(args, message);
  needed = vsnprintf(small, sizeof small, message, args);
  va_end(args);
  if (needed < 0) {
    hostile_host_log_sink(env, instance_name, status, category, message);
    return;
  }
  if ((size_t)needed < sizeof small) {
    hostile_host_log_sink(env, instance_name, status, category, small);
    return;
  }
  {
    char *big = malloc((size_t)needed + 1);
    if (big == NULL) {
      hostile_host_log_sink(env, instance_name, status, category, small);
      return;
    }
    va_start(args, message);
    vsnprintf(big, (size_t)needed + 1, message, args);
    va_end(args);
    hostile_host_log_sink(env, instance_name, status, category, big);
    free(big);
  }
}
