#include "io/file_buffer.hpp"

#include "io/atomic_file.hpp"
#include "io/error.hpp"

#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace georeg::io {

namespace {
// Closes the descriptor on every exit path.
struct Fd {
  int fd;
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
};
}  // namespace

std::string read_file_bytes(const std::string& path, const char* expected) {
  Fd file{::open(path.c_str(), O_RDONLY | O_CLOEXEC)};
  if (file.fd < 0) throw InputError(path, "", std::string("cannot open file: ") + std::strerror(errno));
  struct stat st {};
  if (::fstat(file.fd, &st) != 0) throw InputError(path, "", std::string("cannot stat file: ") + std::strerror(errno));
  if (!S_ISREG(st.st_mode)) throw InputError(path, "", "not a regular file");
  if (st.st_size == 0) require_non_empty(std::string_view(), path, expected);  // throws

  std::string bytes(static_cast<std::size_t>(st.st_size), '\0');
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t got = ::read(file.fd, bytes.data() + done, bytes.size() - done);
    if (got < 0 && errno == EINTR) continue;
    if (got < 0) throw InputError(path, "", std::string("read failed: ") + std::strerror(errno));
    if (got == 0) break;  // the file shrank while reading: parse what is there, bounds checks catch it
    done += static_cast<std::size_t>(got);
  }
  bytes.resize(done);
  return bytes;
}

void require_non_empty(std::string_view bytes, const std::string& name, const char* expected) {
  if (bytes.empty()) throw InputError(name, "", std::string("file is empty, expected ") + expected);
}

void write_file_bytes(const std::string& path, const std::string& bytes) {
  AtomicFile file(path);
  file.stream().write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  file.commit();
}

}  // namespace georeg::io
