#include "tools/lib/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "tools/lib/input_error.hpp"

namespace jtf::tools {

OutputFile::OutputFile(std::string option, std::string path)
    : option_(std::move(option)), path_(std::move(path)) {
  std::error_code error;  // set for a target that does not exist yet: that is fine
  const std::filesystem::file_status status = std::filesystem::status(path_, error);
  const bool exists = std::filesystem::exists(status);
  errno = 0;
  if (exists && std::filesystem::is_directory(status)) fail("is a directory", path_);
  const bool in_place = exists && !std::filesystem::is_regular_file(status);
  if (!in_place) {
    // Beside the target (a symbolic link: beside the file it names), so the rename stays
    // within one file system.
    if (exists) {
      const std::filesystem::path target = std::filesystem::canonical(path_, error);
      if (error) fail("cannot resolve", path_);
      path_ = target.string();
    }
    temporary_ = path_ + ".tmp." + std::to_string(::getpid());
  }
  errno = 0;
  out_.open(in_place ? path_ : temporary_, std::ios::binary | std::ios::trunc);
  if (!out_) fail("cannot create", path_);
}

OutputFile::~OutputFile() {
  if (!committed_ && !temporary_.empty()) {
    out_.close();
    ::unlink(temporary_.c_str());
  }
}

void OutputFile::fail(const std::string& what, const std::string& file) {
  const std::string why = errno != 0 ? std::string(": ") + std::strerror(errno) : "";
  if (out_.is_open()) out_.close();
  if (!temporary_.empty()) ::unlink(temporary_.c_str());
  committed_ = true;  // nothing left to remove
  throw InputError((option_.empty() ? "" : option_ + ": ") + file + ": " + what + why);
}

void OutputFile::commit() {
  errno = 0;
  out_.flush();
  if (!out_) fail("cannot write", path_);
  out_.close();
  if (out_.fail()) fail("cannot write", path_);
  if (temporary_.empty()) {  // a device or a FIFO: written in place
    committed_ = true;
    return;
  }
  const int fd = ::open(temporary_.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0 || ::fsync(fd) != 0) {
    if (fd >= 0) ::close(fd);
    fail("cannot flush", temporary_);
  }
  ::close(fd);
  if (::rename(temporary_.c_str(), path_.c_str()) != 0) fail("cannot rename into place", path_);
  committed_ = true;
  // The rename is in the directory: sync it too (a failure here leaves the new file in place).
  const std::filesystem::path dir = std::filesystem::path(path_).parent_path();
  const int dir_fd = ::open(dir.empty() ? "." : dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir_fd >= 0) {
    ::fsync(dir_fd);
    ::close(dir_fd);
  }
}

std::string write_file_atomically(const std::string& path, const std::string& text) {
  try {
    OutputFile file("", path);
    file.stream() << text;
    file.commit();
    return "";
  } catch (const InputError& e) {
    return e.what();
  }
}

}  // namespace jtf::tools
