#include "run/checkpoint.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "purkinje/types/error.hpp"
#include "purkinje/types/fnv1a64.hpp"

namespace purkinje::app {

namespace {

namespace fs = std::filesystem;

constexpr const char* kChecksumKey = "fnv1a64";
constexpr const char* kStatePrefix = "state-";
constexpr const char* kStateSuffix = ".bin";

std::string errno_text() { return std::strerror(errno); }

void fsync_path(const std::string& path, int flags) {
  const int fd = ::open(path.c_str(), flags | O_CLOEXEC);
  if (fd < 0) throw ResourceError(path + ": cannot open to sync: " + errno_text());
  const int synced = ::fsync(fd);
  const std::string why = errno_text();
  ::close(fd);
  if (synced != 0) throw ResourceError(path + ": fsync failed: " + why);
}

std::string folder_of(const std::string& path) {
  const fs::path parent = fs::path(path).parent_path();
  return parent.empty() ? "." : parent.string();
}

// `key value` lines, then the checksum line over every byte before it.
class Record {
 public:
  Record& put(const std::string& key, const std::string& value) {
    text_ += key + " " + value + "\n";
    return *this;
  }
  Record& put(const std::string& key, std::uint64_t value) { return put(key, std::to_string(value)); }
  std::string sealed() const { return text_ + kChecksumKey + " " + hex64(fnv1a64(text_.data(), text_.size())) + "\n"; }

 private:
  std::string text_;
};

class RecordReader {
 public:
  RecordReader(const std::string& path, const std::string& missing_hint) : path_(path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw CheckpointError(path + ": " + missing_hint);
    std::stringstream s;
    s << in.rdbuf();
    const std::string text = s.str();
    const std::string tail = std::string(kChecksumKey) + " ";
    const std::size_t body_end = text.rfind("\n" + tail);
    if (body_end == std::string::npos || text.empty() || text.back() != '\n')
      throw CheckpointError(path + ": truncated: expected a last line '" + tail + "<16 hex digits>'");
    const std::string body = text.substr(0, body_end + 1);
    const std::string stored = text.substr(body_end + 1 + tail.size(), text.size() - body_end - 2 - tail.size());
    const std::string computed = hex64(fnv1a64(body.data(), body.size()));
    if (stored != computed)
      throw CheckpointError(path + ": bad checksum (file corrupt): " + kChecksumKey + " " + stored + ", the content's is " +
                            computed);
    std::istringstream lines(body);
    std::size_t number = 0;
    for (std::string line; std::getline(lines, line);) {
      ++number;
      const std::size_t space = line.find(' ');
      const std::string key = line.substr(0, space);
      values_[key] = {space == std::string::npos ? "" : line.substr(space + 1), number};
    }
  }

  std::string text(const std::string& key) const { return find(key).first; }
  std::uint64_t number(const std::string& key) const {
    const auto& [value, line] = find(key);
    std::size_t used = 0;
    std::uint64_t x = 0;
    try {
      x = std::stoull(value, &used, 10);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != value.size() || value.front() == '-')
      fail(line, key, "a whole number >= 0, got '" + value + "'");
    return x;
  }
  std::uint64_t hex(const std::string& key) const {
    const auto& [value, line] = find(key);
    std::size_t used = 0;
    std::uint64_t x = 0;
    try {
      x = std::stoull(value, &used, 16);
    } catch (const std::exception&) {
      used = 0;
    }
    if (value.size() != 16 || used != 16) fail(line, key, "16 hex digits, got '" + value + "'");
    return x;
  }
  bool flag(const std::string& key) const {
    const auto& [value, line] = find(key);
    if (value != "true" && value != "false") fail(line, key, "true or false, got '" + value + "'");
    return value == "true";
  }
  bool has(const std::string& key) const { return values_.count(key) != 0; }
  std::size_t line_of(const std::string& key) const { return find(key).second; }
  [[noreturn]] void fail(std::size_t line, const std::string& key, const std::string& expected) const {
    throw CheckpointError(path_ + ":" + std::to_string(line) + ": " + key + ": expected " + expected);
  }

 private:
  const std::pair<std::string, std::size_t>& find(const std::string& key) const {
    const auto it = values_.find(key);
    if (it == values_.end()) throw CheckpointError(path_ + ": " + key + ": missing (expected a line '" + key + " ...')");
    return it->second;
  }

  std::string path_;
  std::map<std::string, std::pair<std::string, std::size_t>> values_;
};

void check_version(const RecordReader& r) {
  const std::uint64_t version = r.number("version");
  if (version != kCheckpointFormatVersion)
    r.fail(r.line_of("version"), "version", std::to_string(kCheckpointFormatVersion) + ", got " + std::to_string(version) +
                                                " (written by another purkinje version)");
}

}  // namespace

std::string hex64(std::uint64_t value) {
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(value));
  return text;
}

std::uint64_t file_fnv1a64(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ResourceError(path + ": cannot open for reading");
  std::uint64_t hash = kFnv1a64Offset;
  std::vector<char> buffer(1 << 16);  // below malloc's mmap threshold: reused, not mapped anew
  while (in) {
    in.read(buffer.data(), static_cast<std::streamsize>(buffer.size()));
    hash = fnv1a64(buffer.data(), static_cast<std::size_t>(in.gcount()), hash);
  }
  if (in.bad()) throw ResourceError(path + ": read failed");
  return hash;
}

void sync_file_and_folder(const std::string& path) {
  fsync_path(path, O_RDONLY);
  fsync_path(folder_of(path), O_RDONLY | O_DIRECTORY);
}

void write_file_atomically(const std::string& path, const std::string& bytes) {
  const std::string tmp = path + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw ResourceError(tmp + ": cannot create: " + errno_text());
  std::size_t written = 0;
  while (written < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + written, bytes.size() - written);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const std::string why = errno_text();
      ::close(fd);
      ::unlink(tmp.c_str());  // no empty or torn temporary left beside the last good file
      throw ResourceError(tmp + ": write failed (disk full?): " + why);
    }
    written += static_cast<std::size_t>(n);
  }
  const int synced = ::fsync(fd);
  const std::string why = errno_text();
  ::close(fd);
  if (synced != 0) {
    ::unlink(tmp.c_str());
    throw ResourceError(tmp + ": fsync failed: " + why);
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string rename_why = errno_text();
    ::unlink(tmp.c_str());
    throw ResourceError(path + ": cannot rename " + tmp + ": " + rename_why);
  }
  fsync_path(folder_of(path), O_RDONLY | O_DIRECTORY);
}

void write_run_record(const std::string& run_dir, const RunRecord& r) {
  Record out;
  out.put("version", kCheckpointFormatVersion).put("task", r.task_path).put("task_fnv1a64", hex64(r.task_fnv));
  out.put("controller", r.controller).put("trials", r.trials).put("seed", r.seed).put("telemetry", r.telemetry);
  out.put("hal", r.hal).put("dds_config", r.dds_file).put("realtime", r.realtime ? "true" : "false");
  for (const RunInputFile& f : r.inputs) out.put("input_" + f.role, hex64(f.fnv) + " " + f.path);
  write_file_atomically((fs::path(run_dir) / kRunRecordName).string(), out.sealed());
}

RunRecord read_run_record(const std::string& run_dir) {
  const std::string path = (fs::path(run_dir) / kRunRecordName).string();
  const RecordReader in(path, "no such file: not a run folder of `purkinje run` (or of one older than --resume)");
  check_version(in);
  RunRecord r;
  r.task_path = in.text("task");
  r.task_fnv = in.hex("task_fnv1a64");
  r.controller = in.text("controller");
  r.trials = in.number("trials");
  r.seed = in.number("seed");
  r.telemetry = in.text("telemetry");
  if (r.telemetry != "first-last" && r.telemetry != "all" && r.telemetry != "none")
    in.fail(in.line_of("telemetry"), "telemetry", "first-last, all or none, got '" + r.telemetry + "'");
  r.hal = in.text("hal");
  if (r.hal != "sim" && r.hal != "dds") in.fail(in.line_of("hal"), "hal", "sim or dds, got '" + r.hal + "'");
  r.dds_file = in.text("dds_config");
  r.realtime = in.flag("realtime");
  for (const char* role : kRunInputRoles) {
    const std::string key = std::string("input_") + role;
    if (!in.has(key)) continue;
    const std::string value = in.text(key);
    const std::size_t used = value.find_first_not_of("0123456789abcdef");
    if (used != 16 || value.size() < 18 || value[16] != ' ')
      in.fail(in.line_of(key), key, "16 hex digits, a space and a path, got '" + value + "'");
    r.inputs.push_back({role, value.substr(17), std::stoull(value.substr(0, 16), nullptr, 16)});
  }
  return r;
}

std::string checkpoint_state_name(std::uint64_t trials_done) {
  std::string name = kStatePrefix;
  name += std::to_string(trials_done);
  return name + kStateSuffix;
}

std::string checkpoint_path(const std::string& run_dir, const std::string& name) {
  return (fs::path(run_dir) / kCheckpointFolder / name).string();
}

void write_checkpoint_progress(const std::string& run_dir, const CheckpointProgress& p) {
  Record out;
  out.put("version", kCheckpointFormatVersion).put("trials_done", p.trials_done).put("ticks_done", p.ticks_done);
  out.put("seed", p.seed).put("task_fnv1a64", hex64(p.task_fnv)).put("controller", p.controller);
  out.put("state_file", p.state_file).put("state_fnv1a64", hex64(p.state_fnv)).put("resumes", p.resumes);
  write_file_atomically(checkpoint_path(run_dir, kCheckpointProgressName), out.sealed());
}

CheckpointProgress read_checkpoint_progress(const std::string& run_dir) {
  const std::string path = checkpoint_path(run_dir, kCheckpointProgressName);
  const RecordReader in(path, "no checkpoint: the run stopped before its first (every checkpoint.every_trials "
                              "trials; 0 turns them off)");
  check_version(in);
  CheckpointProgress p;
  p.trials_done = in.number("trials_done");
  p.ticks_done = in.number("ticks_done");
  p.seed = in.number("seed");
  p.task_fnv = in.hex("task_fnv1a64");
  p.controller = in.text("controller");
  p.state_file = in.text("state_file");
  if (p.state_file.find('/') != std::string::npos)
    in.fail(in.line_of("state_file"), "state_file", "a file name in the checkpoint folder, got '" + p.state_file + "'");
  p.state_fnv = in.hex("state_fnv1a64");
  p.resumes = in.number("resumes");
  return p;
}

void remove_stale_checkpoint_states(const std::string& run_dir, const std::string& keep) {
  std::error_code ec;
  for (const fs::directory_entry& e : fs::directory_iterator(fs::path(run_dir) / kCheckpointFolder, ec)) {
    const std::string name = e.path().filename().string();
    if (name != keep && name.rfind(kStatePrefix, 0) == 0) fs::remove(e.path(), ec);
  }
}

}  // namespace purkinje::app
