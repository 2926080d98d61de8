#include "fuzz_support.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>

namespace rotamag::fuzz {
namespace {

namespace fs = std::filesystem;

const fs::path* made_folder = nullptr;

// Never destroyed, so the atexit clean-up (registered while it is built) still sees it.
const fs::path& scratchFolder() {
  static const fs::path* dir = made_folder = new fs::path([] {
    // $TMPDIR, else /tmp (run_fuzzers.sh points it at a tmpfs: every run writes a file).
    const char* tmp = std::getenv("TMPDIR");
    std::string tmpl = std::string(tmp && *tmp ? tmp : "/tmp") + "/rotamag_fuzz_XXXXXX";
    const char* made = ::mkdtemp(tmpl.data());
    if (!made) fuzzFinding("cannot create a scratch folder");
    const fs::path d(made);
    const fs::path config = fs::path(ROTAMAG_SOURCE_DIR) / "deploy" / "config";
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(config, ec)) fs::create_symlink(e.path(), d / e.path().filename(), ec);
    std::atexit(removeScratchFolder);
    return d;
  }());
  return *dir;
}

}  // namespace

void removeScratchFolder() {
  if (!made_folder) return;
  std::error_code ignored;
  fs::remove_all(*made_folder, ignored);
}

std::string writeInputFile(const uint8_t* data, std::size_t size, const std::string& name) {
  const fs::path p = scratchFolder() / ("fuzz_input_" + name);
  // A fresh file, not a truncated one: ext4 flushes a file truncated and rewritten (auto_da_alloc), ~40 ms a run.
  std::error_code ec;
  fs::remove(p, ec);
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  out.close();
  if (!out) fuzzFinding("cannot write " + p.string());
  return p.string();
}

bool namesFile(const std::string& message, const std::string& path) {
  // The file itself, or a file it references (a calibration, a camera file: resolved into the same folder),
  // which the reader names instead ("<folder>/abc: cannot open file").
  return message.find(path) != std::string::npos ||
         message.find(fs::path(path).filename().string()) != std::string::npos ||
         message.find(fs::path(path).parent_path().string() + "/") != std::string::npos;
}

}  // namespace rotamag::fuzz
