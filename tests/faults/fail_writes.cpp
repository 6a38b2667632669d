// An injected full disk for the fault tests: LD_PRELOAD this library and set
// RADAR4D_FAIL_WRITES_AFTER_BYTES=N; after N bytes have gone to regular files, every further
// write, writev or pwrite to a regular file fails with ENOSPC, as on a full disk. Pipes and
// terminals (stdout, stderr) are left alone, so the program can still say what went wrong.
#include <dlfcn.h>
#include <sys/stat.h>
#include <sys/uio.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdlib>

namespace {

std::atomic<long long> budget{-2};  // -2: not read yet; -1: no limit

long long budget_left() {
  long long b = budget.load();
  if (b == -2) {
    const char* limit = std::getenv("RADAR4D_FAIL_WRITES_AFTER_BYTES");
    long long parsed = limit != nullptr ? std::atoll(limit) : -1;
    budget.compare_exchange_strong(b, parsed);
    b = budget.load();
  }
  return b;
}

bool is_regular_file(int fd) {
  struct stat st {};
  return fstat(fd, &st) == 0 && S_ISREG(st.st_mode);
}

// True when `bytes` more would go past the budget (and then everything after fails too).
bool over_budget(int fd, size_t bytes) {
  if (budget_left() < 0 || !is_regular_file(fd)) return false;
  long long left = budget.load();
  while (true) {
    if (left < static_cast<long long>(bytes)) {
      budget.store(0);
      return true;
    }
    if (budget.compare_exchange_weak(left, left - static_cast<long long>(bytes))) return false;
  }
}

template <typename F>
F real(const char* name) {
  return reinterpret_cast<F>(dlsym(RTLD_NEXT, name));
}

}  // namespace

extern "C" {

ssize_t write(int fd, const void* data, size_t bytes) {
  static const auto next = real<ssize_t (*)(int, const void*, size_t)>("write");
  if (over_budget(fd, bytes)) {
    errno = ENOSPC;
    return -1;
  }
  return next(fd, data, bytes);
}

ssize_t writev(int fd, const struct iovec* parts, int count) {
  static const auto next = real<ssize_t (*)(int, const struct iovec*, int)>("writev");
  size_t bytes = 0;
  for (int i = 0; i < count; ++i) bytes += parts[i].iov_len;
  if (over_budget(fd, bytes)) {
    errno = ENOSPC;
    return -1;
  }
  return next(fd, parts, count);
}

ssize_t pwrite(int fd, const void* data, size_t bytes, off_t offset) {
  static const auto next = real<ssize_t (*)(int, const void*, size_t, off_t)>("pwrite");
  if (over_budget(fd, bytes)) {
    errno = ENOSPC;
    return -1;
  }
  return next(fd, data, bytes, offset);
}

ssize_t pwrite64(int fd, const void* data, size_t bytes, off64_t offset) {
  static const auto next = real<ssize_t (*)(int, const void*, size_t, off64_t)>("pwrite64");
  if (over_budget(fd, bytes)) {
    errno = ENOSPC;
    return -1;
  }
  return next(fd, data, bytes, offset);
}

int posix_fallocate(int fd, off_t offset, off_t length) {
  static const auto next = real<int (*)(int, off_t, off_t)>("posix_fallocate");
  if (over_budget(fd, static_cast<size_t>(length))) return ENOSPC;
  return next(fd, offset, length);
}

int posix_fallocate64(int fd, off64_t offset, off64_t length) {
  static const auto next = real<int (*)(int, off64_t, off64_t)>("posix_fallocate64");
  if (over_budget(fd, static_cast<size_t>(length))) return ENOSPC;
  return next(fd, offset, length);
}

}  // extern "C"
