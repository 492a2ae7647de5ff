// libFuzzer target: the run record (run-record.txt) and the checkpoint's progress record
// (checkpoint/progress.txt), the two files `run --resume` trusts, on arbitrary bytes: both are
// `key value` lines and a checksum line. A CheckpointError is the expected answer to bad input;
// any other exception or a sanitizer report is a bug.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "purkinje/types/error.hpp"
#include "run/checkpoint.hpp"

namespace fs = std::filesystem;

namespace {

const fs::path& run_dir() {
  static const fs::path dir = [] {
    const fs::path d = fs::temp_directory_path() / ("purkinje-fuzz-checkpoint-" + std::to_string(::getpid()));
    fs::create_directories(d / purkinje::app::kCheckpointFolder);
    return d;
  }();
  return dir;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const fs::path& dir = run_dir();
  for (const fs::path& file : {dir / purkinje::app::kRunRecordName,
                               dir / purkinje::app::kCheckpointFolder / purkinje::app::kCheckpointProgressName})
    std::ofstream(file, std::ios::binary | std::ios::trunc).write(reinterpret_cast<const char*>(data),
                                                                  static_cast<std::streamsize>(size));
  try {
    purkinje::app::read_run_record(dir.string());
  } catch (const purkinje::CheckpointError&) {
  }
  try {
    purkinje::app::read_checkpoint_progress(dir.string());
  } catch (const purkinje::CheckpointError&) {
  }
  return 0;
}
