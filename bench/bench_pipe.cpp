// bench_pipe: live throughput through a real pipe (docs/live.md, "Binary and npy streams").
//
//   bench_pipe MERIDIAN WORKDIR [--rate-hz 1000] [--duration-s 3600] [--formats text,binary,npy]
//              [--methods static,inertial,kalman] [--every-s 60,1] [--seed 1]
//
// First (not timed): `MERIDIAN simulate-imu` writes a still strapdown record (navigation grade,
// latitude 45°) to WORKDIR, and this program converts it to raw f64 records (.bin) and a
// structured .npy with the same column names (the text is the shortest round-trip text of each
// double, so the conversion gives the very samples the text solve reads). Then, for each format,
// method and update interval, `cat FILE` writes into a pipe that is the standard input of
// `MERIDIAN solve - --follow --json --every-s E --strapdown --method M ...` (both spawned with an
// argument vector, no shell). Quoted per run:
//   rows/s   = rows of the record / wall time of the solve process (spawn to exit);
//   cpu_s    = user + system time of the solve process (wait4's rusage: the machine may be shared);
//   fwd rows/s = rows up to the last update / time at which that update line arrived (for kalman
//             this leaves out the batch steps at the end, the smoother; for static and inertial
//             it is the live rate too);
//   azimuth  = the final estimate (equal across formats: the same samples in the same order).
#include <fcntl.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "meridian/io/column_source.hpp"

extern char** environ;

namespace {

using Clock = std::chrono::steady_clock;

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::size_t at = 0;
  while (at <= s.size()) {
    const std::size_t c = s.find(',', at);
    out.push_back(s.substr(at, c == std::string::npos ? std::string::npos : c - at));
    if (c == std::string::npos) break;
    at = c + 1;
  }
  return out;
}

bool exists(const std::string& p) {
  struct stat st {};
  return ::stat(p.c_str(), &st) == 0 && st.st_size > 0;
}

// Spawns argv with the given descriptors as stdin/stdout/stderr (-1: inherit; -2: /dev/null).
pid_t spawn(const std::vector<std::string>& args, int in_fd, int out_fd, int err_fd,
            const std::vector<int>& close_fds) {
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  auto redirect = [&](int fd, int to) {
    if (fd == -2)
      posix_spawn_file_actions_addopen(&fa, to, "/dev/null", to == 0 ? O_RDONLY : O_WRONLY, 0);
    else if (fd >= 0)
      posix_spawn_file_actions_adddup2(&fa, fd, to);
  };
  redirect(in_fd, 0);
  redirect(out_fd, 1);
  redirect(err_fd, 2);
  for (int fd : close_fds) posix_spawn_file_actions_addclose(&fa, fd);
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = -1;
  const int rc = ::posix_spawn(&pid, argv[0], &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) throw std::runtime_error("cannot spawn " + args[0] + ": " + std::strerror(rc));
  return pid;
}

int wait_for(pid_t pid, rusage* ru = nullptr) {
  int status = 0;
  rusage r{};
  while (::wait4(pid, &status, 0, &r) < 0 && errno == EINTR) {
  }
  if (ru) *ru = r;
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

// The record's columns as raw f64 records and as a structured .npy (NumPy format 1.0); the rows.
std::size_t convert(const std::string& csv, const std::string& bin, const std::string& npy,
                    std::vector<std::string>& names) {
  auto src = meridian::open_log(csv, {});
  names = src->columns();
  const std::size_t record = names.size() * sizeof(double);
  if (exists(bin) && exists(npy)) {
    struct stat st {};
    ::stat(bin.c_str(), &st);
    return static_cast<std::size_t>(st.st_size) / record;
  }
  std::vector<std::size_t> cols(names.size());
  for (std::size_t i = 0; i < cols.size(); ++i) cols[i] = i;
  std::vector<double> v(names.size());
  std::size_t rows = 0;
  {
    std::ofstream b(bin, std::ios::binary);
    while (src->next(cols, v)) {
      b.write(reinterpret_cast<const char*>(v.data()), static_cast<std::streamsize>(record));
      ++rows;
    }
    if (!b) throw std::runtime_error("cannot write " + bin);
  }
  std::string descr = "[";
  for (const auto& n : names) descr += "('" + n + "', '<f8'), ";
  descr += "]";
  std::string header = "{'descr': " + descr + ", 'fortran_order': False, 'shape': (" + std::to_string(rows) + ",), }";
  // The magic, version, length and the dict padded with spaces to a multiple of 64 bytes, ending in '\n'.
  const std::size_t total = (10 + header.size() + 1 + 63) / 64 * 64;
  header.append(total - 10 - header.size() - 1, ' ');
  header += '\n';
  std::ofstream n(npy, std::ios::binary);
  n.write("\x93NUMPY\x01\x00", 8);
  const char len[2] = {static_cast<char>(header.size() & 0xff), static_cast<char>(header.size() >> 8)};
  n.write(len, 2);
  n << header;
  std::ifstream b(bin, std::ios::binary);
  n << b.rdbuf();
  if (!n) throw std::runtime_error("cannot write " + npy);
  return rows;
}

double json_number(const std::string& line, const char* key) {
  const std::string k = std::string("\"") + key + "\":";
  const auto p = line.find(k);
  if (p == std::string::npos) return NAN;
  return std::strtod(line.c_str() + p + k.size(), nullptr);
}

struct Result {
  double wall_s = 0, cpu_s = 0, fwd_s = 0, fwd_t_s = 0, azimuth_deg = NAN;
  int status = 0;
};

Result run_case(const std::string& meridian, const std::string& file, const std::vector<std::string>& solve_args) {
  int in[2], out[2];
  if (::pipe2(in, O_CLOEXEC) != 0 || ::pipe2(out, O_CLOEXEC) != 0) throw std::runtime_error("pipe");
  const auto t0 = Clock::now();
  std::vector<std::string> args = {meridian, "solve", "-", "--follow", "--json"};
  args.insert(args.end(), solve_args.begin(), solve_args.end());
  const pid_t solve = spawn(args, in[0], out[1], -2, {});
  const pid_t writer = spawn({"/bin/cat", file}, -2, in[1], -1, {});
  ::close(in[0]);
  ::close(in[1]);
  ::close(out[1]);
  Result r;
  std::string buf, last_update, final_line;
  char chunk[65536];
  double last_update_at = 0;
  for (;;) {
    const ssize_t got = ::read(out[0], chunk, sizeof chunk);
    if (got < 0 && errno == EINTR) continue;
    if (got <= 0) break;
    const double at = std::chrono::duration<double>(Clock::now() - t0).count();
    buf.append(chunk, static_cast<std::size_t>(got));
    for (std::size_t nl; (nl = buf.find('\n')) != std::string::npos; buf.erase(0, nl + 1)) {
      const std::string line = buf.substr(0, nl);
      if (line.find("\"state\":") != std::string::npos) {
        last_update = line;
        last_update_at = at;
      } else {
        final_line = line;
      }
    }
  }
  ::close(out[0]);
  rusage ru{};
  r.status = wait_for(solve, &ru);
  r.wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
  wait_for(writer);
  r.cpu_s = static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
            1e-6 * static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
  r.fwd_s = last_update_at;
  r.fwd_t_s = json_number(last_update, "t_s");
  r.azimuth_deg = json_number(final_line, "azimuth_deg");
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr,
                 "usage: bench_pipe MERIDIAN WORKDIR [--rate-hz R] [--duration-s D] [--formats text,binary,npy] "
                 "[--methods static,inertial,kalman] [--every-s 60,1] [--seed N]\n");
    return 2;
  }
  const std::string meridian = argv[1], dir = argv[2];
  std::string rate = "1000", duration = "3600", seed = "1";
  std::vector<std::string> formats = {"text", "binary", "npy"}, methods = {"static", "inertial", "kalman"},
                           every = {"60", "1"};
  for (int i = 3; i + 1 < argc; i += 2) {
    const std::string k = argv[i], v = argv[i + 1];
    if (k == "--rate-hz")
      rate = v;
    else if (k == "--duration-s")
      duration = v;
    else if (k == "--formats")
      formats = split(v);
    else if (k == "--methods")
      methods = split(v);
    else if (k == "--every-s")
      every = split(v);
    else if (k == "--seed")
      seed = v;
    else {
      std::fprintf(stderr, "bench_pipe: unknown option %s\n", k.c_str());
      return 2;
    }
  }
  const std::string stem = dir + "/pipe_" + rate + "hz_" + duration + "s_seed" + seed;
  const std::string csv = stem + ".csv", bin = stem + ".bin", npy = stem + ".npy";
  const std::vector<std::string> site = {"--strapdown", "--latitude-deg", "45", "--imu-grade", "navigation"};
  try {
    if (!exists(csv)) {
      const pid_t p =
          spawn({meridian, "simulate-imu", csv, "--latitude-deg", "45", "--heading-deg", "30", "--duration-s", duration,
                 "--sample-rate-hz", rate, "--imu-grade", "navigation", "--seed", seed},
                -2, -2, -1, {});
      if (wait_for(p) != 0) throw std::runtime_error("simulate-imu failed");
    }
    std::vector<std::string> names;
    const std::size_t rows = convert(csv, bin, npy, names);
    std::string layout;
    for (const auto& n : names) layout += (layout.empty() ? "" : ",") + n + ":f64";
    std::printf("record: %s, %zu rows (%s Hz, %s s); solve - --follow --json %s ...\n", csv.c_str(), rows, rate.c_str(),
                duration.c_str(), "--strapdown --latitude-deg 45 --imu-grade navigation");
    std::printf("%-7s %-9s %7s %10s %8s %8s %12s %14s %18s\n", "format", "method", "every_s", "rows", "wall_s", "cpu_s",
                "rows/s", "fwd rows/s", "azimuth_deg");
    for (const auto& m : methods)
      for (const auto& e : every)
        for (const auto& f : formats) {
          std::vector<std::string> a = site;
          a.insert(a.end(), {"--method", m, "--every-s", e});
          if (f == "binary") a.insert(a.end(), {"--binary-layout", layout});
          const std::string& file = f == "text" ? csv : f == "binary" ? bin : npy;
          const Result r = run_case(meridian, file, a);
          const double rate_hz = std::strtod(rate.c_str(), nullptr);
          const double fwd_rows = std::round(r.fwd_t_s * rate_hz);
          std::printf("%-7s %-9s %7s %10zu %8.3f %8.3f %12.3e %14.3e %18.12f%s\n", f.c_str(), m.c_str(), e.c_str(),
                      rows, r.wall_s, r.cpu_s, static_cast<double>(rows) / r.wall_s,
                      r.fwd_s > 0 ? fwd_rows / r.fwd_s : NAN, r.azimuth_deg,
                      r.status == 0 ? "" : (" exit " + std::to_string(r.status)).c_str());
          std::fflush(stdout);
        }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_pipe: %s\n", e.what());
    return 1;
  }
  return 0;
}
