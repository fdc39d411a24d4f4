// no_chmod [--fd-too] COMMAND ARGS...: runs COMMAND with chmod(2) and fchmodat(2) (and, with
// --fd-too, fchmod(2)) failing with EPERM, through a seccomp filter that exec keeps: what a file
// system refusing mode changes does. For test/scenarios/cli_params_update_check.sh.
// Exit 77 (a skip) if seccomp filters cannot be installed here.
#include <linux/filter.h>
#include <linux/seccomp.h>
#include <sys/prctl.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <cerrno>
#include <cstddef>
#include <cstdio>
#include <cstring>
#include <vector>

int main(int argc, char** argv) {
  int first = 1;
  const bool fd_too = argc > 1 && std::strcmp(argv[1], "--fd-too") == 0;
  if (fd_too) ++first;
  if (first >= argc) {
    std::fprintf(stderr, "usage: no_chmod [--fd-too] COMMAND ARGS...\n");
    return 2;
  }
  std::vector<long> denied{SYS_fchmodat};
#ifdef SYS_chmod
  denied.push_back(SYS_chmod);
#endif
#ifdef SYS_fchmodat2
  denied.push_back(SYS_fchmodat2);
#endif
  if (fd_too) denied.push_back(SYS_fchmod);
  // BPF_STMT and BPF_JUMP without their C casts: load the call's number; per denied one, if equal
  // return EPERM, else skip that return; allow the rest.
  auto op = [](unsigned code, unsigned k, unsigned char jt = 0, unsigned char jf = 0) {
    return sock_filter{static_cast<unsigned short>(code), jt, jf, k};
  };
  std::vector<sock_filter> filter{op(BPF_LD | BPF_W | BPF_ABS, offsetof(seccomp_data, nr))};
  for (long nr : denied) {
    filter.push_back(op(BPF_JMP | BPF_JEQ | BPF_K, static_cast<unsigned>(nr), 0, 1));
    filter.push_back(op(BPF_RET | BPF_K, SECCOMP_RET_ERRNO | (EPERM & SECCOMP_RET_DATA)));
  }
  filter.push_back(op(BPF_RET | BPF_K, SECCOMP_RET_ALLOW));
  const sock_fprog program{static_cast<unsigned short>(filter.size()), filter.data()};
  if (::prctl(PR_SET_NO_NEW_PRIVS, 1, 0, 0, 0) != 0 || ::prctl(PR_SET_SECCOMP, SECCOMP_MODE_FILTER, &program) != 0) {
    std::fprintf(stderr, "no_chmod: cannot install a seccomp filter: %s\n", std::strerror(errno));
    return 77;
  }
  ::execvp(argv[first], argv + first);
  std::fprintf(stderr, "no_chmod: cannot run %s: %s\n", argv[first], std::strerror(errno));
  return 127;
}
