// Fuzz targets read files, as users' programs do: this puts the fuzzer's bytes into a file of
// a private temporary folder (one per process, removed at exit), under a name of the caller's
// choosing, so the reader sees the extension that selects it.
#pragma once

#include <stdlib.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

namespace tetmesh_fuzz {

class InputFolder {
 public:
  InputFolder() {
    const char* tmp = getenv("TMPDIR");
    std::string tmpl = std::string(tmp && *tmp ? tmp : "/tmp") + "/tetmesh_fuzz_XXXXXX";
    if (mkdtemp(tmpl.data())) dir_ = tmpl;
  }
  ~InputFolder() {
    for (const std::string& f : written_) std::remove(f.c_str());
    if (!dir_.empty()) rmdir(dir_.c_str());
  }
  InputFolder(const InputFolder&) = delete;
  InputFolder& operator=(const InputFolder&) = delete;

  // Path of dir/name holding exactly the given bytes; "" if the folder or file failed.
  std::string write(const std::string& name, const uint8_t* data, size_t size) {
    if (dir_.empty()) return "";
    const std::string path = dir_ + "/" + name;
    std::FILE* f = std::fopen(path.c_str(), "wb");
    if (!f) return "";
    const bool ok = size == 0 || std::fwrite(data, 1, size, f) == size;
    if (std::fclose(f) != 0 || !ok) return "";
    remember(path);
    return path;
  }
  // Removes dir/name if an earlier input left it there.
  void remove(const std::string& name) { std::remove((dir_ + "/" + name).c_str()); }
  // A path in the folder for the target to write to (removed at exit).
  std::string scratch(const std::string& name) {
    const std::string path = dir_ + "/" + name;
    remember(path);
    return path;
  }

 private:
  void remember(const std::string& path) {
    for (const std::string& f : written_)
      if (f == path) return;
    written_.push_back(path);
  }
  std::string dir_;
  std::vector<std::string> written_;
};

// One folder for the whole run: libFuzzer calls the target millions of times.
inline InputFolder& input_folder() {
  static InputFolder folder;
  return folder;
}

}  // namespace tetmesh_fuzz
