#include "reports/process.h"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <sstream>

namespace obsverify::reports {

bool FoundInPath(const std::string& name) {
  const char* path = std::getenv("PATH");
  if (path == nullptr) return false;
  std::stringstream dirs(path);
  for (std::string dir; std::getline(dirs, dir, ':');) {
    const std::string file = (dir.empty() ? "." : dir) + "/" + name;
    if (::access(file.c_str(), X_OK) == 0) return true;
  }
  return false;
}

ProcessResult RunProcess(const std::vector<std::string>& argv, const std::string& working_dir,
                         const std::string& stdout_path, const std::string& stderr_path) {
  ProcessResult r;
  if (argv.empty()) {
    r.error = "no program";
    return r;
  }
  // Everything the child needs is prepared before fork: after it, only async-signal-safe calls.
  std::vector<std::string> storage = argv;
  std::vector<char*> args;
  for (std::string& a : storage) args.push_back(a.data());
  args.push_back(nullptr);
  const std::string out = stdout_path.empty() ? "/dev/null" : stdout_path;
  const std::string err = stderr_path.empty() ? "/dev/null" : stderr_path;
  int pipe_fd[2];  // the child reports a failed chdir/open/exec through it (close-on-exec)
  if (::pipe2(pipe_fd, O_CLOEXEC) != 0) {
    r.error = std::string("pipe: ") + std::strerror(errno);
    return r;
  }
  const pid_t pid = ::fork();
  if (pid < 0) {
    r.error = std::string("fork: ") + std::strerror(errno);
    ::close(pipe_fd[0]);
    ::close(pipe_fd[1]);
    return r;
  }
  if (pid == 0) {
    ::close(pipe_fd[0]);
    int code = 0;
    if (!working_dir.empty() && ::chdir(working_dir.c_str()) != 0) code = 1;
    const int in = code == 0 ? ::open("/dev/null", O_RDONLY) : -1;
    const int o = code == 0 ? ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644) : -1;
    const int e = code == 0 ? ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644) : -1;
    if (code == 0 && (in < 0 || o < 0 || e < 0)) code = 2;
    if (code == 0) {
      ::dup2(in, 0);
      ::dup2(o, 1);
      ::dup2(e, 2);
      ::execvp(args[0], args.data());
      code = 3;
    }
    const int why = errno;
    const int msg[2] = {code, why};
    [[maybe_unused]] const ssize_t n = ::write(pipe_fd[1], msg, sizeof msg);
    ::_exit(127);
  }
  ::close(pipe_fd[1]);
  int msg[2] = {0, 0};
  const ssize_t n = ::read(pipe_fd[0], msg, sizeof msg);
  ::close(pipe_fd[0]);
  int raw = 0;
  while (::waitpid(pid, &raw, 0) < 0 && errno == EINTR) {
  }
  if (n == static_cast<ssize_t>(sizeof msg)) {
    static const char* const kWhat[] = {"", "cannot enter ", "cannot open the streams in ",
                                        "cannot run "};
    const std::string where = msg[0] == 3 ? argv[0] : working_dir;
    r.error = std::string(kWhat[msg[0] & 3]) + where + ": " + std::strerror(msg[1]);
    return r;
  }
  r.started = true;
  if (WIFEXITED(raw)) {
    r.exit_status = WEXITSTATUS(raw);
    if (r.exit_status != 0)
      r.error = argv[0] + " exited with status " + std::to_string(r.exit_status);
  } else {
    r.error = argv[0] + " was killed by signal " + std::to_string(WTERMSIG(raw));
  }
  return r;
}

}  // namespace obsverify::reports
