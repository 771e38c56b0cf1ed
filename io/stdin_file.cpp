#include "io/stdin_file.hpp"

#include "io/error.hpp"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>

namespace georeg::io {

StdinFile::StdinFile() {
  std::string tmpl = (std::filesystem::temp_directory_path() / "georeg_stdin_XXXXXX").string();
  const int fd = ::mkstemp(tmpl.data());
  if (fd < 0) throw InputError("<stdin>", "", "cannot create a temporary file to hold standard input");
  ::close(fd);
  path_ = tmpl;
  std::ofstream out(path_, std::ios::binary | std::ios::trunc);
  out << std::cin.rdbuf();
  if (!out) {
    std::remove(path_.c_str());
    throw InputError("<stdin>", "", "cannot store standard input (disk full?)");
  }
}

StdinFile::~StdinFile() { std::remove(path_.c_str()); }

}  // namespace georeg::io
