/* Swaps two names with renameat2(RENAME_EXCHANGE) in a loop until it is sent SIGTERM, then
   puts them back where they were. Used by report_races.sh to swap a report's subfolder with a
   symbolic link to an outside folder while `obsverify reproduce` replaces the report.
   Usage: swap_loop A B */
#define _GNU_SOURCE
#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <sys/syscall.h>
#include <unistd.h>

#ifndef RENAME_EXCHANGE
#define RENAME_EXCHANGE (1 << 1)
#endif

static volatile sig_atomic_t stop = 0;
static void on_term(int sig) {
  (void)sig;
  stop = 1;
}

static int exchange(const char* a, const char* b) {
  return (int)syscall(SYS_renameat2, AT_FDCWD, a, AT_FDCWD, b, RENAME_EXCHANGE);
}

int main(int argc, char** argv) {
  if (argc != 3) {
    fprintf(stderr, "usage: swap_loop A B\n");
    return 2;
  }
  signal(SIGTERM, on_term);
  long swaps = 0;
  while (!stop)
    if (exchange(argv[1], argv[2]) == 0) ++swaps;
  /* An odd count leaves them exchanged: swap once more. */
  if (swaps % 2 == 1 && exchange(argv[1], argv[2]) == 0) ++swaps;
  printf("%ld\n", swaps);
  return 0;
}
