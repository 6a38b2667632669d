// TMVA4D checkpoints: parity with a PyTorch model written from the spec (tmva4d_reference.py):
// its randomised state_dict imported here must give its outputs within 1e-4; an exported
// state_dict must load in Python with every tensor identical; the native checkpoint must round-
// trip; and every kind of bad file must end as InputError (library) or exit code 2 (CLI).
#include <caffe2/serialize/inline_container.h>
#include <gtest/gtest.h>
#include <torch/serialize.h>

#include <cstdio>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <random>
#include <string>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "infer/metrics/decision_threshold.hpp"
#include "infer/model/checkpoint.hpp"
#include "infer/model/tmva4d.hpp"
#include "tests/support/cli_support.hpp"

namespace radar4d::infer {
namespace {

namespace fs = std::filesystem;
using radar4d::testing::CommandResult;
using radar4d::testing::quote;
using radar4d::testing::run_command;
using radar4d::testing::run_radar4d;
using radar4d::testing::TempDir;

constexpr double kParityTolerance = 1e-4;
const fs::path kReferenceScript = fs::path(RADAR4D_SOURCE_DIR) / "tests/infer/model/tmva4d_reference.py";

class CheckpointTest : public ::testing::Test {
 protected:
  void SetUp() override {
    torch::set_num_threads(2);
    torch::manual_seed(11);
  }

  // Runs the reference for one case "name:variant:width:batch[:flags]" (see the script)
  // and returns its folder, holding state_dict.pt and io.pt.
  fs::path make_reference(const std::string& reference_case) {
    const CommandResult r = run_command(std::string(RADAR4D_PYTHON) + " " + quote(kReferenceScript) + " make " +
                                        quote(dir_.path()) + " " + reference_case);
    EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
    std::printf("%s", r.out.c_str());
    return dir_ / reference_case.substr(0, reference_case.find(':'));
  }

  TempDir dir_;
};

struct ParityResult {
  double max_abs_diff = 0.0;
  Tmva4dNet net{nullptr};
  std::map<std::string, torch::Tensor> io;
};

torch::Tensor forward(Tmva4dNet& net, const std::map<std::string, torch::Tensor>& io) {
  torch::NoGradGuard no_grad;
  return net->forward(io.at("input.ea"), io.at("input.da"), io.at("input.ed"), io.at("input.er"), io.at("input.ra"));
}

// Imports the reference's state_dict into a native checkpoint, loads that, and runs the
// reference's inputs through it.
ParityResult check_parity(const fs::path& folder, const std::string& variant, double width) {
  const CheckpointSummary imported =
      import_checkpoint(ImportRequest{folder / "state_dict.pt", variant, width, folder / "native.ckpt"});
  EXPECT_EQ(imported.variant, variant);
  ParityResult result;
  result.net = load_checkpoint(folder / "native.ckpt").net;
  EXPECT_FALSE(result.net->is_training());
  result.io = read_state_dict(folder / "io.pt");
  const torch::Tensor expected = result.io.at("output");
  const torch::Tensor actual = forward(result.net, result.io);
  EXPECT_EQ(actual.sizes(), expected.sizes());
  // Outputs far from constant, so agreeing on them means something.
  EXPECT_GT(expected.std().item<double>(), 0.1);
  result.max_abs_diff = (actual - expected).abs().max().item<double>();
  std::printf("%s at width %g: max |C++ - PyTorch| = %.3g (max |output| %.3g)\n", variant.c_str(), width,
              result.max_abs_diff, expected.abs().max().item<double>());
  EXPECT_LE(result.max_abs_diff, kParityTolerance);
  return result;
}

TEST_F(CheckpointTest, MatchesPyTorchReferenceCnn5FullWidth) {
  check_parity(make_reference("cnn5:tmva4d-cnn-5:1.0:1"), "tmva4d-cnn-5", 1.0);
}

// Saved as if from a GPU: the storages say "cuda:0" and import maps them to the CPU.
TEST_F(CheckpointTest, MatchesPyTorchReferenceCnn1SavedFromCuda) {
  check_parity(make_reference("cnn1:tmva4d-cnn-1:0.125:2:cuda"), "tmva4d-cnn-1", 0.125);
}

// Saved like the public training code: {"state_dict": sd, "epoch": 3, ...}.
TEST_F(CheckpointTest, MatchesPyTorchReferenceCnn7FromTrainingCheckpoint) {
  check_parity(make_reference("cnn7:tmva4d-cnn-7:0.125:2:nested"), "tmva4d-cnn-7", 0.125);
}

TEST_F(CheckpointTest, MatchesPyTorchReferenceIntConvLstmLightAndPeepholesMatter) {
  ParityResult parity =
      check_parity(make_reference("light:tmva4d-intconvlstm-light:0.125:2"), "tmva4d-intconvlstm-light", 0.125);
  // The agreement depends on the peepholes: without them the output moves far beyond tolerance.
  {
    torch::NoGradGuard no_grad;
    for (auto& p : parity.net->named_parameters()) {
      if (p.key().find(".W_c") != std::string::npos) p.value().zero_();
    }
  }
  const double without_peepholes = (forward(parity.net, parity.io) - parity.io.at("output")).abs().max().item<double>();
  EXPECT_GT(without_peepholes, 100 * kParityTolerance);
}

// C++ → Python: every tensor of the exported state_dict torch.equal to what it was made from
// (which was pickled with protocol 4, so that reading it covers the newer opcodes).
TEST_F(CheckpointTest, ExportedStateDictLoadsInPythonIdentically) {
  const fs::path folder = make_reference("export:tmva4d-cnn-1:0.125:1:nested:protocol4");
  import_checkpoint(ImportRequest{folder / "state_dict.pt", "tmva4d-cnn-1", 0.125, folder / "native.ckpt"});
  const CheckpointSummary exported = export_checkpoint(folder / "native.ckpt", folder / "exported.pt");
  EXPECT_EQ(exported.variant, "tmva4d-cnn-1");
  EXPECT_EQ(exported.tensors, static_cast<std::int64_t>(read_state_dict(folder / "exported.pt").size()));
  const CommandResult r = run_command(std::string(RADAR4D_PYTHON) + " " + quote(kReferenceScript) + " compare " +
                                      quote(folder / "state_dict.pt") + " " + quote(folder / "exported.pt"));
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("tensors identical"), std::string::npos) << r.out;
}

// Every parameter and buffer random, so a round trip that dropped or mixed any would show.
void randomise(Tmva4dNet& net) {
  torch::NoGradGuard no_grad;
  for (auto& p : net->named_parameters()) p.value().uniform_(-1, 1);
  for (auto& b : net->named_buffers()) {
    if (b.key().ends_with("num_batches_tracked")) {
      b.value().fill_(1234);
    } else {
      b.value().uniform_(0.5, 1.5);
    }
  }
}

Tmva4dNet random_net(const std::string& variant, double width) {
  Tmva4dNet net(Tmva4dOptions{variant, width});
  randomise(net);
  return net;
}

void expect_same_state(Tmva4dNet& a, Tmva4dNet& b) {
  const auto pa = a->named_parameters(), pb = b->named_parameters();
  ASSERT_EQ(pa.size(), pb.size());
  for (const auto& p : pa) EXPECT_TRUE(torch::equal(p.value(), pb[p.key()])) << p.key();
  const auto ba = a->named_buffers(), bb = b->named_buffers();
  ASSERT_EQ(ba.size(), bb.size());
  for (const auto& x : ba) EXPECT_TRUE(torch::equal(x.value(), bb[x.key()])) << x.key();
}

TEST_F(CheckpointTest, NativeCheckpointRoundTripsTensorsAndMeta) {
  Tmva4dNet net = random_net("tmva4d-intconvlstm-light", 0.0625);
  const nlohmann::json extra = {{"normalisation", {{"ea", {{"min_val", -3.5}, {"max_val", 41.25}}}}},
                                {"epoch", 7},
                                {"decision", decision_json(0.85, "Validation", 0.61, 0.38)}};
  save_checkpoint(dir_ / "sub" / "model.ckpt", net, extra);
  EXPECT_FALSE(fs::exists(temporary_path_for(dir_ / "sub" / "model.ckpt")));
  const LoadedCheckpoint loaded = load_checkpoint(dir_ / "sub" / "model.ckpt");
  Tmva4dNet copy = loaded.net;
  expect_same_state(net, copy);
  EXPECT_FALSE(copy->is_training());
  EXPECT_EQ(copy->variant().name, "tmva4d-intconvlstm-light");
  EXPECT_EQ(copy->width(), 0.0625);
  nlohmann::json expected_meta = extra;
  expected_meta["variant"] = "tmva4d-intconvlstm-light";
  expected_meta["width"] = 0.0625;
  expected_meta["classes"] = 2;
  expected_meta["frames"] = 5;
  EXPECT_EQ(loaded.meta, expected_meta);
  EXPECT_EQ(person_threshold_of(loaded.meta, "model.ckpt"), 0.85);
  EXPECT_EQ(loaded.meta.at("decision").at("chosen_on"), "Validation");
  nlohmann::json argmax_meta = loaded.meta;
  argmax_meta.erase("decision");
  EXPECT_EQ(person_threshold_of(argmax_meta, "model.ckpt"), std::nullopt) << "no decision: argmax";

  const CheckpointSummary summary = summarize_checkpoint(dir_ / "sub" / "model.ckpt");
  EXPECT_EQ(summary.parameters, count_trainable_parameters(*net));
  EXPECT_EQ(summary.tensors, static_cast<std::int64_t>(net->named_parameters().size() + net->named_buffers().size()));
  EXPECT_EQ(summary.frames, 5);
}

// The ConvLSTM's time padding is architecture: recorded in the metadata and restored.
TEST_F(CheckpointTest, ConvLstmTimePaddingRoundTrips) {
  Tmva4dNet net(Tmva4dOptions{"tmva4d-convlstm", 0.0625, 2, 0});
  randomise(net);
  save_checkpoint(dir_ / "convlstm.ckpt", net, nlohmann::json::object());
  const LoadedCheckpoint loaded = load_checkpoint(dir_ / "convlstm.ckpt");
  EXPECT_EQ(loaded.meta.at("convlstm_time_padding"), 0);
  Tmva4dNet copy = loaded.net;
  EXPECT_EQ(copy->convlstm_time_padding(), 0);
  expect_same_state(net, copy);
  // Other variants record nothing of it.
  Tmva4dNet cnn = random_net("tmva4d-cnn-1", 0.0625);
  save_checkpoint(dir_ / "cnn.ckpt", cnn, nlohmann::json::object());
  EXPECT_FALSE(load_checkpoint(dir_ / "cnn.ckpt").meta.contains("convlstm_time_padding"));
}

TEST_F(CheckpointTest, StateDictRoundTripsAndKeepsTypes) {
  Tmva4dNet net = random_net("tmva4d-cnn-3", 0.125);
  write_state_dict(dir_ / "sd.pt", net);
  const auto tensors = read_state_dict(dir_ / "sd.pt");
  EXPECT_EQ(tensors.at("ea_encoding_branch.single_3dconv_block1.block.1.num_batches_tracked").scalar_type(),
            torch::kInt64);
  EXPECT_EQ(tensors.at("ea_encoding_branch.single_3dconv_block1.block.1.num_batches_tracked").item<std::int64_t>(),
            1234);
  Tmva4dNet copy(Tmva4dOptions{"tmva4d-cnn-3", 0.125});
  assign_state_dict(copy, tensors, "sd.pt");
  expect_same_state(net, copy);
}

// A raw pickle of `value` as torch.save would write it, for hand-made files.
void write_pickle(const fs::path& file, const c10::IValue& value) {
  const std::vector<char> bytes = torch::pickle_save(value);
  std::ofstream(file, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

c10::impl::GenericDict generic_dict() { return c10::impl::GenericDict(c10::StringType::get(), c10::AnyType::get()); }

TEST_F(CheckpointTest, ReadStateDictDropsTheDataParallelPrefixAndConvertsTypes) {
  c10::Dict<std::string, torch::Tensor> sd;
  sd.insert("module.ea_final.weight", torch::ones({2, 3, 1, 1}, torch::kFloat64));
  sd.insert("module.ea_final.bias", torch::ones({2}, torch::kFloat16));
  sd.insert("module.bn.num_batches_tracked", torch::tensor(5, torch::kInt32));
  write_pickle(dir_ / "dp.pt", sd);
  const auto tensors = read_state_dict(dir_ / "dp.pt");
  ASSERT_EQ(tensors.size(), 3u);
  EXPECT_EQ(tensors.at("ea_final.weight").scalar_type(), torch::kFloat32);
  EXPECT_EQ(tensors.at("ea_final.bias").scalar_type(), torch::kFloat32);
  EXPECT_EQ(tensors.at("bn.num_batches_tracked").scalar_type(), torch::kInt64);
}

// Message of the InputError that `f` raises; fails the test when it raises none.
template <typename F>
std::string input_error_of(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected radar4d::InputError";
  return "";
}

TEST_F(CheckpointTest, NonTensorEntriesAreErrorsInAPlainStateDictAndSkippedInATrainingCheckpoint) {
  c10::impl::GenericDict plain = generic_dict();
  plain.insert("ea_final.weight", torch::ones({2, 3, 1, 1}));
  plain.insert("epoch", std::int64_t{3});
  write_pickle(dir_ / "plain.pt", plain);
  const std::string message = input_error_of([&] { read_state_dict(dir_ / "plain.pt"); });
  EXPECT_NE(message.find((dir_ / "plain.pt").string() + ": entry 'epoch' is an int, not a tensor"), std::string::npos)
      << message;

  c10::impl::GenericDict training = generic_dict();
  training.insert("state_dict", plain);
  training.insert("epoch", std::int64_t{3});
  write_pickle(dir_ / "training.pt", training);
  const auto tensors = read_state_dict(dir_ / "training.pt");
  ASSERT_EQ(tensors.size(), 1u);
  EXPECT_TRUE(tensors.count("ea_final.weight"));

  write_pickle(dir_ / "list.pt", c10::List<std::int64_t>({1, 2}));
  EXPECT_NE(input_error_of([&] { read_state_dict(dir_ / "list.pt"); }).find("expected a state_dict"),
            std::string::npos);
}

TEST_F(CheckpointTest, MissingTruncatedAndForeignFilesAreInputErrors) {
  Tmva4dNet net = random_net("tmva4d-cnn-1", 0.125);
  save_checkpoint(dir_ / "good.ckpt", net);
  const std::string bytes = radar4d::testing::read_bytes(dir_ / "good.ckpt");
  radar4d::testing::write_text(dir_ / "half.ckpt", bytes.substr(0, bytes.size() / 2));
  radar4d::testing::write_text(dir_ / "text.ckpt", "not a checkpoint\n");
  radar4d::testing::write_text(dir_ / "empty.ckpt", "");
  for (const char* name : {"missing.ckpt", "half.ckpt", "text.ckpt", "empty.ckpt"}) {
    const std::string file = (dir_ / name).string();
    EXPECT_EQ(input_error_of([&] { load_checkpoint(file); }).rfind(file + ": ", 0), 0u) << name;
    EXPECT_EQ(input_error_of([&] { read_state_dict(file); }).rfind(file + ": ", 0), 0u) << name;
  }
  EXPECT_NE(input_error_of([&] { load_checkpoint(dir_ / "half.ckpt"); }).find("truncated"), std::string::npos);
}

// `source` (a torch.save zip) with its data.pkl replaced by `pickle`, valid as a zip.
void write_with_pickle(const fs::path& source, const fs::path& target, const std::string& pickle) {
  caffe2::serialize::PyTorchStreamReader reader(source.string());
  caffe2::serialize::PyTorchStreamWriter writer(target.string());
  for (const std::string& name : reader.getAllRecords()) {
    if (name == "version" || name == ".data/version") continue;  // the writer adds its own
    if (name == "data.pkl") {
      writer.writeRecord(name, pickle.data(), pickle.size());
    } else {
      const auto [data, size] = reader.getRecord(name);
      writer.writeRecord(name, data.get(), size);
    }
  }
  writer.writeEndOfFile();
}

// Damage inside a well-formed zip reaches the pickle reader itself: it must end as InputError
// (or, for a harmless byte, a successful read), never a crash or another exception.
TEST_F(CheckpointTest, CorruptedPicklesAreInputErrorsNeverCrashes) {
  c10::Dict<std::string, torch::Tensor> sd;
  sd.insert("a.weight", torch::rand({3, 2}));
  sd.insert("a.bias", torch::rand({3}).to(torch::kFloat64));
  sd.insert("bn.num_batches_tracked", torch::tensor(7, torch::kInt64));
  write_pickle(dir_ / "source.pt", sd);
  const auto [data, size] = caffe2::serialize::PyTorchStreamReader((dir_ / "source.pt").string()).getRecord("data.pkl");
  const std::string pickle(static_cast<const char*>(data.get()), size);

  std::mt19937 random(3);
  int errors = 0;
  for (int trial = 0; trial < 400; ++trial) {
    std::string damaged = pickle;
    if (trial % 4 == 0) {
      damaged.resize(random() % damaged.size());
    } else {
      for (int flips = 1 + trial % 3; flips > 0; --flips)
        damaged[random() % damaged.size()] = static_cast<char>(random());
    }
    write_with_pickle(dir_ / "source.pt", dir_ / "damaged.pt", damaged);
    try {
      read_state_dict(dir_ / "damaged.pt");
    } catch (const InputError& e) {
      ++errors;
      EXPECT_EQ(std::string(e.what()).rfind((dir_ / "damaged.pt").string() + ": ", 0), 0u) << e.what();
    } catch (const std::exception& e) {
      ADD_FAILURE() << "trial " << trial << ": " << e.what();
    }
  }
  EXPECT_GT(errors, 200);
}

TEST_F(CheckpointTest, PlainStateDictWhereACheckpointIsExpectedSaysToImportIt) {
  Tmva4dNet net = random_net("tmva4d-cnn-1", 0.125);
  write_state_dict(dir_ / "sd.pt", net);
  EXPECT_NE(input_error_of([&] {
              load_checkpoint(dir_ / "sd.pt");
            }).find("this is a PyTorch state_dict, not a radar4d checkpoint; import it with radar4d models import"),
            std::string::npos);
}

// The checkpoint's pickle with its metadata replaced by `edit(meta)`.
void edit_meta(const fs::path& from, const fs::path& to, const std::function<void(nlohmann::json&)>& edit) {
  const std::string bytes = radar4d::testing::read_bytes(from);
  c10::impl::GenericDict root = torch::pickle_load(std::vector<char>(bytes.begin(), bytes.end())).toGenericDict();
  nlohmann::json meta = nlohmann::json::parse(root.at("meta").toStringRef());
  edit(meta);
  root.insert_or_assign("meta", meta.dump());
  write_pickle(to, root);
}

TEST_F(CheckpointTest, MetadataThatDoesNotFitTheTensorsIsAnInputError) {
  Tmva4dNet net = random_net("tmva4d-cnn-3", 0.125);
  save_checkpoint(dir_ / "cnn3.ckpt", net);
  // Variant and frames both say CNN-5: the tensors give it away.
  edit_meta(dir_ / "cnn3.ckpt", dir_ / "as-cnn5.ckpt", [](nlohmann::json& m) {
    m["variant"] = "tmva4d-cnn-5";
    m["frames"] = 5;
  });
  const std::string tensors_message = input_error_of([&] { load_checkpoint(dir_ / "as-cnn5.ckpt"); });
  EXPECT_NE(tensors_message.find("tensors of the tmva4d-cnn-5 network at width 0.125 are missing: "
                                 "ea_encoding_branch.double_3dconv_block1.block.0.weight"),
            std::string::npos)
      << tensors_message;
  EXPECT_NE(tensors_message.find("are not part of the tmva4d-cnn-5 network at width 0.125: "
                                 "da_encoding_branch.single_3dconv_block1.block.0.bias"),
            std::string::npos)
      << tensors_message;

  const std::vector<std::pair<std::function<void(nlohmann::json&)>, std::string>> edits = {
      {[](nlohmann::json& m) { m["variant"] = "tmva4d-cnn-5"; }, "\"frames\" is 3, but tmva4d-cnn-5 takes 5 frames"},
      {[](nlohmann::json& m) { m["variant"] = "tmvanet"; }, "tmvanet"},
      {[](nlohmann::json& m) { m["width"] = 0.25; },
       "has shape (16, 1, 3, 3, 3), the tmva4d-cnn-3 network at width 0.25 expects (32, 1, 3, 3, 3)"},
      {[](nlohmann::json& m) { m["width"] = -1; }, "width"},
      {[](nlohmann::json& m) { m.erase("classes"); }, "no \"classes\" entry"},
      {[](nlohmann::json& m) { m = nlohmann::json::array(); }, "expected a JSON object"},
      // A person decision threshold outside (0, 1), or not a number.
      {[](nlohmann::json& m) { m["decision"] = {{"person_threshold", 1.5}}; }, "\"person_threshold\" is a number in (0, 1)"},
      {[](nlohmann::json& m) { m["decision"] = {{"person_threshold", "high"}}; }, "\"decision\" must be an object"},
      {[](nlohmann::json& m) { m["decision"] = 0.9; }, "\"decision\" must be an object"},
  };
  for (const auto& [edit, expected] : edits) {
    edit_meta(dir_ / "cnn3.ckpt", dir_ / "edited.ckpt", edit);
    const std::string message = input_error_of([&] { load_checkpoint(dir_ / "edited.ckpt"); });
    EXPECT_NE(message.find(expected), std::string::npos) << message;
  }

  const std::string bytes = radar4d::testing::read_bytes(dir_ / "cnn3.ckpt");
  c10::impl::GenericDict root = torch::pickle_load(std::vector<char>(bytes.begin(), bytes.end())).toGenericDict();
  root.insert_or_assign("version", std::int64_t{2});
  write_pickle(dir_ / "v2.ckpt", root);
  EXPECT_NE(input_error_of([&] { load_checkpoint(dir_ / "v2.ckpt"); }).find("checkpoint version 2"), std::string::npos);
}

TEST_F(CheckpointTest, ImportOfAnotherVariantOrWidthNamesTheOffendingTensors) {
  Tmva4dNet net = random_net("tmva4d-cnn-5", 0.125);
  write_state_dict(dir_ / "cnn5.pt", net);
  const std::string width_message = input_error_of([&] {
    import_checkpoint(ImportRequest{dir_ / "cnn5.pt", "tmva4d-cnn-5", 0.25, dir_ / "out.ckpt"});
  });
  EXPECT_NE(
      width_message.find((dir_ / "cnn5.pt").string() +
                         ": tensor ea_encoding_branch.double_3dconv_block1.block.0.weight has shape (16, 1, 3, 3, "
                         "3), the tmva4d-cnn-5 network at width 0.25 expects (32, 1, 3, 3, 3)"),
      std::string::npos)
      << width_message;
  const std::string variant_message = input_error_of([&] {
    import_checkpoint(ImportRequest{dir_ / "cnn5.pt", "tmva4d-cnn-1", 0.125, dir_ / "out.ckpt"});
  });
  EXPECT_NE(variant_message.find("are missing: ea_encoding_branch.single_conv_block0.block.0.weight"),
            std::string::npos)
      << variant_message;
  EXPECT_FALSE(fs::exists(dir_ / "out.ckpt"));
  EXPECT_THROW(import_checkpoint(ImportRequest{dir_ / "cnn5.pt", "tmva4d-cnn-5", 0.125, dir_ / "cnn5.pt"}), UsageError);
}

TEST_F(CheckpointTest, CliImportExportAndShow) {
  Tmva4dNet net = random_net("tmva4d-cnn-1", 0.125);
  write_state_dict(dir_ / "sd.pt", net);
  const auto imported = run_radar4d("models import " + quote(dir_ / "sd.pt") +
                                    " --model tmva4d-cnn-1 --width 0.125 --out " + quote(dir_ / "model.ckpt"));
  ASSERT_EQ(imported.exit_code, 0) << imported.err;
  EXPECT_NE(imported.out.find("tmva4d-cnn-1"), std::string::npos) << imported.out;
  EXPECT_NE(imported.out.find("tensors"), std::string::npos) << imported.out;
  Tmva4dNet loaded = load_checkpoint(dir_ / "model.ckpt").net;
  expect_same_state(net, loaded);

  const auto exported =
      run_radar4d("models export " + quote(dir_ / "model.ckpt") + " --out " + quote(dir_ / "back.pt"));
  ASSERT_EQ(exported.exit_code, 0) << exported.err;
  Tmva4dNet back(Tmva4dOptions{"tmva4d-cnn-1", 0.125});
  assign_state_dict(back, read_state_dict(dir_ / "back.pt"), "back.pt");
  expect_same_state(net, back);

  const auto shown = run_radar4d("models show " + quote(dir_ / "model.ckpt"));
  ASSERT_EQ(shown.exit_code, 0) << shown.err;
  EXPECT_NE(shown.out.find("\"imported_from\": \"sd.pt\""), std::string::npos) << shown.out;
}

TEST_F(CheckpointTest, CliBadInputExitsWithCodeTwoNamingTheFile) {
  Tmva4dNet net = random_net("tmva4d-cnn-1", 0.125);
  write_state_dict(dir_ / "sd.pt", net);
  save_checkpoint(dir_ / "model.ckpt", net);
  const std::string bytes = radar4d::testing::read_bytes(dir_ / "model.ckpt");
  radar4d::testing::write_text(dir_ / "half.ckpt", bytes.substr(0, bytes.size() / 2));

  struct BadCase {
    std::string args;
    fs::path named;  // the file the message must name
    fs::path out;    // must not appear
  };
  const std::vector<BadCase> cases = {
      {"models import " + quote(dir_ / "sd.pt") + " --model tmva4d-cnn-5 --width 0.125 --out " + quote(dir_ / "a.ckpt"),
       dir_ / "sd.pt", dir_ / "a.ckpt"},
      {"models import " + quote(dir_ / "half.ckpt") + " --model tmva4d-cnn-1 --width 0.125 --out " +
           quote(dir_ / "b.ckpt"),
       dir_ / "half.ckpt", dir_ / "b.ckpt"},
      {"models export " + quote(dir_ / "half.ckpt") + " --out " + quote(dir_ / "c.pt"), dir_ / "half.ckpt",
       dir_ / "c.pt"},
      {"models export " + quote(dir_ / "sd.pt") + " --out " + quote(dir_ / "d.pt"), dir_ / "sd.pt", dir_ / "d.pt"},
      {"models show " + quote(dir_ / "missing.ckpt"), dir_ / "missing.ckpt", dir_ / "none"},
  };
  for (const BadCase& c : cases) {
    const CommandResult r = run_radar4d(c.args);
    EXPECT_EQ(r.exit_code, 2) << c.args << "\n" << r.err;
    EXPECT_EQ(r.err.rfind("radar4d: error: " + c.named.string() + ": ", 0), 0u) << r.err;
    EXPECT_FALSE(fs::exists(c.out)) << c.out;
  }
  EXPECT_EQ(
      run_radar4d("models import " + quote(dir_ / "sd.pt") + " --model tmva4d-cnn-9 --out " + quote(dir_ / "e.ckpt"))
          .exit_code,
      2);
  EXPECT_EQ(run_radar4d("models import " + quote(dir_ / "sd.pt") + " --out " + quote(dir_ / "e.ckpt")).exit_code, 2);
}

}  // namespace
}  // namespace radar4d::infer
