// radar4d_tmva4d_bench: milliseconds per frame of TMVA4D-CNN-5 inference (batch 1, random inputs)
// at full width and at width 1/4, three ways, from the same run:
//   1. ours: Tmva4dInference (infer/model/inference_net.hpp: batch norm folded, Conv3d as Conv2d
//      over stacked time slices, channels-last, inference mode);
//   2. our plain Tmva4dNet forward in eval mode under NoGradGuard;
//   3. the peer: PyTorch eager in Python, tests/infer/model/tmva4d_reference.py's network with
//      this program's weights and inputs (bench/tmva4d_peer.py: model.eval(), torch.no_grad(),
//      default memory format), a child process that times a frame whenever asked, so that the
//      three run in turn, one frame each per round, and see the same machine load (shared
//      machines are noisy). Its logits are compared with ours, so the peer provably computes
//      the same function.
// Each way gets its warm-up frames first; figures are best, median and worst over the rounds, and
// the load average before and after is printed beside them. This process keeps freed memory for
// reuse (keep_freed_memory_for_reuse(), which helps the plain Tmva4dNet as much as ours) unless
// --default-malloc; the peer runs with glibc's default malloc unless --peer-keeps-freed-memory
// gives it the same settings through glibc's environment tunables. A second section times the choice
// behind the Conv3d rewrite: one Conv3d(f → f, 3×3×3) over 3 frames of a 256×128 view as Conv3d
// (what Tmva4dNet runs) and as a Conv2d over the stacked slices, NCHW and channels-last.
// Target: ours >= 1.2x faster than PyTorch eager at full width (medians), reported, not enforced.
// Exit status 0 when ours agrees with Tmva4dNet and with the peer (max difference <= 1e-3), 1 when
// not, 2 on a usage error or a peer that does not start.
#include <c10/core/InferenceMode.h>
#include <torch/torch.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include "infer/model/inference_net.hpp"
#include "infer/model/tmva4d.hpp"

extern char** environ;

namespace fs = std::filesystem;
using namespace radar4d::infer;

namespace {

using Clock = std::chrono::steady_clock;

double elapsed_ms(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

struct Timing {
  double best_ms = 0, median_ms = 0, worst_ms = 0;
};

Timing summarise(std::vector<double> ms) {
  std::sort(ms.begin(), ms.end());
  return {ms.front(), ms[ms.size() / 2], ms.back()};
}

std::string load_average() {
  std::string load = "?";
  if (std::ifstream in("/proc/loadavg"); in) std::getline(in, load);
  return load.substr(0, load.find(' '));
}

// The Python peer as a child process talking over two pipes (bench/tmva4d_peer.py's protocol).
class PeerProcess {
 public:
  PeerProcess(std::vector<std::string> argv, const std::vector<std::string>& extra_environment) {
    int to_child[2], from_child[2];
    if (pipe(to_child) != 0 || pipe(from_child) != 0) return;
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, to_child[0], STDIN_FILENO);
    posix_spawn_file_actions_adddup2(&actions, from_child[1], STDOUT_FILENO);
    for (int fd : {to_child[0], to_child[1], from_child[0], from_child[1]}) posix_spawn_file_actions_addclose(&actions, fd);
    std::vector<char*> args;
    for (std::string& a : argv) args.push_back(a.data());
    args.push_back(nullptr);
    std::vector<char*> environment;
    for (char** e = environ; *e != nullptr; ++e) environment.push_back(*e);
    for (const std::string& e : extra_environment) environment.push_back(const_cast<char*>(e.c_str()));
    environment.push_back(nullptr);
    const bool spawned = posix_spawn(&pid_, args[0], &actions, nullptr, args.data(), environment.data()) == 0;
    posix_spawn_file_actions_destroy(&actions);
    close(to_child[0]);
    close(from_child[1]);
    if (!spawned) {
      close(to_child[1]);
      close(from_child[0]);
      pid_ = -1;
      return;
    }
    requests_ = fdopen(to_child[1], "w");
    replies_ = fdopen(from_child[0], "r");
  }
  ~PeerProcess() {
    if (requests_ != nullptr) {
      std::fputs("quit\n", requests_);
      std::fclose(requests_);
    }
    if (replies_ != nullptr) std::fclose(replies_);
    if (pid_ > 0) waitpid(pid_, nullptr, 0);
  }
  PeerProcess(const PeerProcess&) = delete;
  PeerProcess& operator=(const PeerProcess&) = delete;

  std::optional<std::string> read_line() {
    if (replies_ == nullptr) return std::nullopt;
    std::string line;
    char buffer[4096];
    while (std::fgets(buffer, sizeof(buffer), replies_) != nullptr) {
      line += buffer;
      if (!line.empty() && line.back() == '\n') return line;
    }
    return std::nullopt;
  }
  // The peer's logits, written by it as raw float32 to `file`.
  std::optional<torch::Tensor> output(const fs::path& file, at::IntArrayRef shape) {
    const std::string request = "output " + file.string() + "\n";
    if (requests_ == nullptr || std::fputs(request.c_str(), requests_) < 0 || std::fflush(requests_) != 0) return std::nullopt;
    const std::optional<std::string> reply = read_line();
    if (!reply || reply->rfind("saved", 0) != 0) return std::nullopt;
    torch::Tensor logits = torch::empty(shape);
    std::ifstream in(file, std::ios::binary);
    in.read(reinterpret_cast<char*>(logits.data_ptr<float>()), static_cast<std::streamsize>(logits.nbytes()));
    if (in.gcount() != static_cast<std::streamsize>(logits.nbytes())) return std::nullopt;
    return logits;
  }
  // One timed frame; its milliseconds as the peer measured them.
  std::optional<double> time_frame() {
    if (requests_ == nullptr || std::fputs("time 1\n", requests_) < 0 || std::fflush(requests_) != 0) return std::nullopt;
    const std::optional<std::string> reply = read_line();
    if (!reply || reply->rfind("ms ", 0) != 0) return std::nullopt;
    return std::strtod(reply->c_str() + 3, nullptr);
  }

 private:
  pid_t pid_ = -1;
  FILE* requests_ = nullptr;
  FILE* replies_ = nullptr;
};

[[noreturn]] void usage(const char* argv0, int code) {
  std::printf(
      "usage: %s [--rounds N] [--warmup N] [--threads N] [--width W]... [--default-malloc]\n"
      "          [--peer-keeps-freed-memory]\n"
      "  --rounds N   timed frames per way and width, in interleaved rounds (default 5)\n"
      "  --warmup N   untimed frames per way before the rounds (default 1)\n"
      "  --threads N  LibTorch threads, ours and the peer's (default 2)\n"
      "  --width W    network width multiplier, repeatable (default: 1 and 0.25)\n"
      "  --default-malloc            this process without keep_freed_memory_for_reuse()\n"
      "  --peer-keeps-freed-memory   the peer with the same malloc settings as ours\n",
      argv0);
  std::exit(code);
}

std::vector<torch::Tensor> random_inputs() {
  std::vector<torch::Tensor> inputs;
  for (RadarView view : kRadarViews) {
    const auto [h, w] = view_size(view);
    inputs.push_back(torch::rand({1, 1, 5, h, w}));
  }
  return inputs;
}

void print_row(const char* what, const Timing& t) {
  std::printf("    %-42s %9.1f %9.1f %9.1f\n", what, t.best_ms, t.median_ms, t.worst_ms);
}

struct WidthResult {
  double width = 0;
  Timing ours, plain, peer;
  bool have_peer = false;
  double difference_to_plain = 0, difference_to_peer = 0;  // max |ours − other|
};

// A dict of named tensors as torch.save writes it, for the peer's torch.load.
void save_tensors(const fs::path& file, const std::vector<std::pair<std::string, torch::Tensor>>& tensors) {
  c10::Dict<std::string, torch::Tensor> dict;
  for (const auto& [name, tensor] : tensors) dict.insert(name, tensor.detach());
  const std::vector<char> bytes = torch::pickle_save(dict);
  std::ofstream(file, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

// Times the three ways at one width; nullopt when the peer does not start.
std::optional<WidthResult> bench_width(double width, int rounds, int warmup, int threads,
                                       const std::vector<std::string>& peer_environment, const fs::path& folder) {
  torch::manual_seed(1);
  Tmva4dNet net(Tmva4dOptions{"tmva4d-cnn-5", width});
  net->eval();
  const Tmva4dInference fast(*net);
  const std::vector<torch::Tensor> in = random_inputs();
  auto run_ours = [&] { return fast.forward(in[0], in[1], in[2], in[3], in[4]); };
  auto run_plain = [&] {
    torch::NoGradGuard no_grad;
    return net->forward(in[0], in[1], in[2], in[3], in[4]);
  };

  std::vector<std::pair<std::string, torch::Tensor>> state;
  for (const auto& p : net->named_parameters()) state.emplace_back(p.key(), p.value());
  for (const auto& b : net->named_buffers()) state.emplace_back(b.key(), b.value());
  save_tensors(folder / "state_dict.pt", state);
  save_tensors(folder / "inputs.pt", {{"ea", in[0]}, {"da", in[1]}, {"ed", in[2]}, {"er", in[3]}, {"ra", in[4]}});
  PeerProcess peer({RADAR4D_PYTHON, RADAR4D_SOURCE_DIR "/bench/tmva4d_peer.py", "--width", std::to_string(width),
                    "--threads", std::to_string(threads), "--warmup", std::to_string(warmup), "--state-dict",
                    (folder / "state_dict.pt").string(), "--inputs", (folder / "inputs.pt").string()},
                   peer_environment);
  const std::optional<std::string> ready = peer.read_line();
  if (!ready || ready->rfind("ready", 0) != 0) {
    std::fprintf(stderr, "the PyTorch peer did not start (%s %s/bench/tmva4d_peer.py)\n", RADAR4D_PYTHON,
                 RADAR4D_SOURCE_DIR);
    return std::nullopt;
  }

  WidthResult result;
  result.width = width;
  {
    const torch::Tensor expected = run_plain();
    const std::optional<torch::Tensor> peer_logits = peer.output(folder / "logits.f32", expected.sizes());
    c10::InferenceMode inference;
    const torch::Tensor ours = run_ours();
    result.difference_to_plain = (ours - expected).abs().max().item<double>();
    result.difference_to_peer =
        peer_logits ? (ours - *peer_logits).abs().max().item<double>() : std::numeric_limits<double>::infinity();
  }
  for (int i = 0; i < warmup; ++i) {
    run_ours();
    run_plain();
  }
  std::vector<double> ours, plain, eager;
  for (int round = 0; round < rounds; ++round) {
    // The order turns each round, so that no way always follows the same one.
    for (int k = 0; k < 3; ++k) {
      switch ((round + k) % 3) {
        case 0: {
          const auto start = Clock::now();
          run_ours();
          ours.push_back(elapsed_ms(start));
          break;
        }
        case 1: {
          const auto start = Clock::now();
          run_plain();
          plain.push_back(elapsed_ms(start));
          break;
        }
        case 2:
          if (const std::optional<double> ms = peer.time_frame()) eager.push_back(*ms);
          break;
      }
    }
  }
  result.ours = summarise(ours);
  result.plain = summarise(plain);
  result.have_peer = !eager.empty();
  if (result.have_peer) result.peer = summarise(eager);
  return result;
}

// One Conv3d(f → f, 3×3×3, padding (0, 1, 1)) over 3 frames of 256×128 → 1 frame, four ways.
void bench_conv3d_rewrite(std::int64_t filters, int rounds) {
  const torch::Tensor x = torch::rand({1, filters, 3, 256, 128});
  const torch::Tensor weight = torch::rand({filters, filters, 3, 3, 3}) - 0.5;
  const torch::Tensor bias = torch::rand({filters});
  const torch::Tensor stacked = x.permute({0, 2, 1, 3, 4}).reshape({1, 3 * filters, 256, 128});
  const torch::Tensor stacked_weight = weight.permute({0, 2, 1, 3, 4}).reshape({filters, 3 * filters, 3, 3});
  const torch::Tensor stacked_cl = stacked.contiguous(at::MemoryFormat::ChannelsLast);
  const torch::Tensor stacked_weight_cl = stacked_weight.contiguous(at::MemoryFormat::ChannelsLast);
  const torch::Tensor x_cl = x.contiguous(at::MemoryFormat::ChannelsLast3d);
  const torch::Tensor weight_cl = weight.contiguous(at::MemoryFormat::ChannelsLast3d);
  c10::InferenceMode inference;
  const std::vector<std::pair<const char*, std::function<torch::Tensor()>>> ways = {
      {"Conv3d, NCDHW (Tmva4dNet, PyTorch)", [&] { return torch::conv3d(x, weight, bias, 1, {0, 1, 1}).select(2, 0); }},
      {"Conv3d, channels-last-3d", [&] { return torch::conv3d(x_cl, weight_cl, bias, 1, {0, 1, 1}).select(2, 0); }},
      {"Conv2d over stacked slices, NCHW", [&] { return torch::conv2d(stacked, stacked_weight, bias, 1, 1); }},
      {"Conv2d over stacked slices, channels-last (ours)",
       [&] { return torch::conv2d(stacked_cl, stacked_weight_cl, bias, 1, 1); }},
  };
  const torch::Tensor reference = ways[0].second();
  std::vector<std::vector<double>> ms(ways.size());
  for (const auto& way : ways) way.second();
  for (int round = 0; round < rounds; ++round) {
    for (std::size_t w = 0; w < ways.size(); ++w) {
      const auto start = Clock::now();
      ways[w].second();
      ms[w].push_back(elapsed_ms(start));
    }
  }
  std::printf("  %ld filters (%.2f GFLOP)\n", static_cast<long>(filters),
              2.0 * filters * filters * 27 * 256 * 128 / 1e9);
  for (std::size_t w = 0; w < ways.size(); ++w) {
    const double difference = (ways[w].second() - reference).abs().max().item<double>();
    const double scale = reference.abs().max().item<double>();
    std::printf("    %-48s %9.2f %9.2f %9.2f   max rel. diff %.1e\n", ways[w].first, summarise(ms[w]).best_ms,
                summarise(ms[w]).median_ms, summarise(ms[w]).worst_ms, difference / scale);
  }
}

}  // namespace

int main(int argc, char** argv) {
  int rounds = 5, warmup = 1, threads = 2;
  bool default_malloc = false, peer_keeps_freed_memory = false;
  std::vector<double> widths;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) usage(argv[0], 2);
      return argv[++i];
    };
    try {
      if (a == "--rounds") rounds = std::stoi(value());
      else if (a == "--warmup") warmup = std::stoi(value());
      else if (a == "--threads") threads = std::stoi(value());
      else if (a == "--width") widths.push_back(std::stod(value()));
      else if (a == "--default-malloc") default_malloc = true;
      else if (a == "--peer-keeps-freed-memory") peer_keeps_freed_memory = true;
      else if (a == "--help" || a == "-h") usage(argv[0], 0);
      else {
        std::fprintf(stderr, "unknown option '%s'\n", a.c_str());
        usage(argv[0], 2);
      }
    } catch (const std::logic_error&) {
      usage(argv[0], 2);
    }
  }
  if (rounds < 1 || warmup < 0 || threads < 1) usage(argv[0], 2);
  for (double w : widths) {
    if (!(w > 0 && w <= 4)) usage(argv[0], 2);
  }
  if (widths.empty()) widths = {1.0, 0.25};
  set_inference_threads(threads);
  const bool ours_keeps_freed_memory = !default_malloc && keep_freed_memory_for_reuse();
  // glibc's tunables for what keep_freed_memory_for_reuse() sets with mallopt.
  const std::vector<std::string> peer_environment =
      peer_keeps_freed_memory
          ? std::vector<std::string>{"MALLOC_MMAP_THRESHOLD_=1073741824", "MALLOC_TRIM_THRESHOLD_=2147483647"}
          : std::vector<std::string>{};

  std::string folder_template = (fs::temp_directory_path() / "radar4d-tmva4d-bench-XXXXXX").string();
  if (mkdtemp(folder_template.data()) == nullptr) {
    std::fprintf(stderr, "mkdtemp failed\n");
    return 2;
  }
  const fs::path folder = folder_template;
  const std::string load_before = load_average();
  std::vector<WidthResult> results;
  for (double width : widths) {
    std::optional<WidthResult> result = bench_width(width, rounds, warmup, threads, peer_environment, folder);
    if (!result) {
      fs::remove_all(folder);
      return 2;
    }
    results.push_back(*result);
  }
  fs::remove_all(folder);
  const std::string load_after = load_average();

  std::printf("radar4d_tmva4d_bench: TMVA4D-CNN-5, batch 1, random inputs, %d LibTorch threads, %d rounds "
              "(load average %s before, %s after, %ld cores)\n",
              threads, rounds, load_before.c_str(), load_after.c_str(), sysconf(_SC_NPROCESSORS_ONLN));
  std::printf("  malloc: freed memory %s in this process (ours, Tmva4dNet), %s in the peer\n",
              ours_keeps_freed_memory ? "kept for reuse" : "default", peer_keeps_freed_memory ? "kept for reuse" : "default");
  std::printf("  ms per frame                                     best    median     worst\n");
  bool agree = true;
  for (const WidthResult& r : results) {
    std::printf("  width %g (%d filters)\n", r.width, scaled_channels(128, r.width));
    print_row("ours: Tmva4dInference", r.ours);
    print_row("Tmva4dNet eval forward (LibTorch)", r.plain);
    if (r.have_peer) print_row("PyTorch eager, tmva4d_peer.py (peer)", r.peer);
    std::printf("    ours vs Tmva4dNet: %.2fx (medians), %.2fx (bests)\n", r.plain.median_ms / r.ours.median_ms,
                r.plain.best_ms / r.ours.best_ms);
    if (r.have_peer) {
      const double ratio = r.peer.median_ms / r.ours.median_ms;
      std::printf("    ours vs PyTorch eager: %.2fx (medians), %.2fx (bests)", ratio, r.peer.best_ms / r.ours.best_ms);
      if (r.width == 1.0) std::printf("; target >= 1.2x (medians): %s", ratio >= 1.2 ? "PASS" : "FAIL");
      std::printf("\n");
    }
    std::printf("    max |ours - Tmva4dNet| %.1e, max |ours - peer| %.1e (same weights and inputs)\n",
                r.difference_to_plain, r.difference_to_peer);
    agree = agree && r.difference_to_plain <= 1e-3 && r.difference_to_peer <= 1e-3;
  }

  std::printf("  Conv3d(f -> f, 3x3x3) over 3 frames of a 256x128 view, ms (best, median, worst of %d)\n", 2 * rounds);
  for (std::int64_t filters : {16, 32, 128}) bench_conv3d_rewrite(filters, 2 * rounds);
  return agree ? 0 : 1;
}
