#!/usr/bin/python3
"""TMVA4D in PyTorch, written from shared/spec/tmva4d.md (not from our C++), as the reference
the C++ networks are checked against (tests/infer/model/test_checkpoint.cpp).

The modules carry the public code's names (and ours for the other variants' temporal blocks,
as infer/model/tmva4d.hpp documents them), so torch.save(model.state_dict()) is what a user
of the public code hands to `radar4d models import`.

    tmva4d_reference.py make OUT_DIR CASE...   CASE = name:variant:width:batch[:flag...]
        writes OUT_DIR/name/state_dict.pt (every parameter and BatchNorm buffer randomised)
        and OUT_DIR/name/io.pt ({"input.ea", ..., "input.ra", "output"}, eval mode). Flags:
        nested: the state_dict saved as {"state_dict": sd, "epoch": 3, ...} like the public
        training code; cuda: its storages recorded as saved from "cuda:0" (rewritten in the
        zip, so no GPU is needed to make it); protocol4: pickled with protocol 4, not 2.
    tmva4d_reference.py compare EXPECTED ACTUAL
        exit 0 when ACTUAL (a torch.load-able state_dict) holds exactly EXPECTED's names, each
        tensor torch.equal with the same dtype; otherwise exit 1 naming the first difference.
"""
import os
import sys
import zipfile

import numpy
import torch
import torch.nn as nn
import torch.nn.functional as F

VIEWS = ("ea", "da", "ed", "er", "ra")  # the public code's forward order
VIEW_SIZE = {"ea": (128, 128), "da": (256, 128), "ra": (256, 128), "ed": (128, 256), "er": (128, 256)}

# variant: (frames T, temporal block, IntConvLSTM hidden size at full width)
VARIANTS = {
    "tmva4d-cnn-1": (1, "conv2d", 0),
    "tmva4d-cnn-3": (3, "conv3d-1", 0),
    "tmva4d-cnn-5": (5, "conv3d-2", 0),
    "tmva4d-cnn-7": (7, "conv3d-3", 0),
    "tmva4d-convlstm": (5, "convlstm", 0),
    "tmva4d-intconvlstm-light": (5, "intconvlstm", 64),
    "tmva4d-intconvlstm-medium": (5, "intconvlstm", 96),
    "tmva4d-intconvlstm-heavy": (5, "intconvlstm", 128),
}


def scaled(full, width):
    # Exact for the widths the tests use (multiples of 1/128); the spec rounds half away from zero.
    return max(1, int(full * width + 0.5))


class ConvBlock(nn.Module):
    """Conv2d(bias) -> BatchNorm2d -> LeakyReLU(0.01)."""

    def __init__(self, in_ch, out_ch, k, pad, dil):
        super().__init__()
        self.block = nn.Sequential(nn.Conv2d(in_ch, out_ch, k, padding=pad, dilation=dil),
                                   nn.BatchNorm2d(out_ch), nn.LeakyReLU(0.01))

    def forward(self, x):
        return self.block(x)


class DoubleConvBlock(nn.Module):
    def __init__(self, in_ch, out_ch):
        super().__init__()
        self.block = nn.Sequential(nn.Conv2d(in_ch, out_ch, 3, padding=1), nn.BatchNorm2d(out_ch), nn.LeakyReLU(0.01),
                                   nn.Conv2d(out_ch, out_ch, 3, padding=1), nn.BatchNorm2d(out_ch), nn.LeakyReLU(0.01))

    def forward(self, x):
        return self.block(x)


class Conv3dBlocks(nn.Module):
    """count x (Conv3d(3, padding (tpad, 1, 1)) -> BatchNorm3d -> LeakyReLU(0.01)) in one Sequential."""

    def __init__(self, in_ch, out_ch, count, tpad):
        super().__init__()
        layers = []
        for i in range(count):
            layers += [nn.Conv3d(in_ch if i == 0 else out_ch, out_ch, 3, padding=(tpad, 1, 1)),
                       nn.BatchNorm3d(out_ch), nn.LeakyReLU(0.01)]
        self.block = nn.Sequential(*layers)

    def forward(self, x):
        return self.block(x)


class ConvLSTM(nn.Module):
    """Shi et al. 2015 with per-pixel peepholes, over a whole (B, C, T, H, W) sequence."""

    def __init__(self, in_ch, hidden, height, width):
        super().__init__()
        self.hidden = hidden
        self.conv = nn.Conv2d(in_ch + hidden, 4 * hidden, 3, padding=1)
        self.W_ci = nn.Parameter(torch.zeros(1, hidden, height, width))
        self.W_cf = nn.Parameter(torch.zeros(1, hidden, height, width))
        self.W_co = nn.Parameter(torch.zeros(1, hidden, height, width))

    def forward(self, x):
        batch, _, frames, height, width = x.shape
        h = x.new_zeros(batch, self.hidden, height, width)
        c = x.new_zeros(batch, self.hidden, height, width)
        states = []
        for t in range(frames):
            gi, gf, gg, go = torch.split(self.conv(torch.cat([x[:, :, t], h], dim=1)), self.hidden, dim=1)
            i = torch.sigmoid(gi + self.W_ci * c)
            f = torch.sigmoid(gf + self.W_cf * c)
            c = f * c + i * torch.tanh(gg)
            o = torch.sigmoid(go + self.W_co * c)
            h = o * torch.tanh(c)
            states.append(h)
        return torch.stack(states, dim=2)


class ASPPBlock(nn.Module):
    def __init__(self, in_ch, out_ch):
        super().__init__()
        self.global_avg_pool = nn.AvgPool2d((64, 64))
        self.conv1_1x1 = nn.Conv2d(in_ch, out_ch, 1)
        self.single_conv_block1_1x1 = ConvBlock(in_ch, out_ch, 1, 0, 1)
        self.single_conv_block1_3x3 = ConvBlock(in_ch, out_ch, 3, 6, 6)
        self.single_conv_block2_3x3 = ConvBlock(in_ch, out_ch, 3, 12, 12)
        self.single_conv_block3_3x3 = ConvBlock(in_ch, out_ch, 3, 18, 18)

    def forward(self, x):
        pooled = F.interpolate(self.global_avg_pool(x), size=(64, 64), mode="bilinear", align_corners=False)
        return torch.cat((self.single_conv_block1_1x1(x), self.single_conv_block1_3x3(x),
                          self.single_conv_block2_3x3(x), self.single_conv_block3_3x3(x), self.conv1_1x1(pooled)), 1)


class EncodingBranch(nn.Module):
    def __init__(self, variant, view, filters, hidden):
        super().__init__()
        _, temporal, _ = VARIANTS[variant]
        self.temporal, self.view = temporal, view
        height, width = VIEW_SIZE[view]
        channels = filters
        if temporal == "conv2d":
            self.single_conv_block0 = ConvBlock(1, filters, 3, 1, 1)
        elif temporal == "conv3d-1":
            self.single_3dconv_block1 = Conv3dBlocks(1, filters, 1, 0)
        elif temporal == "conv3d-2":
            self.double_3dconv_block1 = Conv3dBlocks(1, filters, 2, 0)
        elif temporal == "conv3d-3":
            self.triple_3dconv_block1 = Conv3dBlocks(1, filters, 3, 0)
        elif temporal == "convlstm":
            self.double_3dconv_block1 = Conv3dBlocks(1, filters, 2, 1)
            self.convlstm1 = ConvLSTM(filters, filters, height, width)
            self.convlstm2 = ConvLSTM(filters, filters, height, width)
        else:
            self.convlstm1 = ConvLSTM(1, hidden, height, width)
            self.single_3dconv_block1 = Conv3dBlocks(hidden, hidden, 1, 0)
            self.convlstm2 = ConvLSTM(hidden, hidden, height, width)
            self.single_3dconv_block2 = Conv3dBlocks(hidden, hidden, 1, 0)
            channels = hidden
        self.double_conv_block2 = DoubleConvBlock(channels, filters)
        self.single_conv_block1_1x1 = ConvBlock(filters, filters, 1, 0, 1)

    def forward(self, x):
        if self.temporal == "conv2d":
            x = self.single_conv_block0(x[:, :, 0])
        elif self.temporal == "conv3d-1":
            x = self.single_3dconv_block1(x)[:, :, 0]
        elif self.temporal == "conv3d-2":
            x = self.double_3dconv_block1(x)[:, :, 0]
        elif self.temporal == "conv3d-3":
            x = self.triple_3dconv_block1(x)[:, :, 0]
        elif self.temporal == "convlstm":
            x = self.convlstm2(self.convlstm1(self.double_3dconv_block1(x)))[:, :, -1]
        else:
            x = self.single_3dconv_block2(self.convlstm2(self.single_3dconv_block1(self.convlstm1(x))))[:, :, 0]
        # First pooling to 128x128; the zero padding comes after the activation.
        if self.view in ("ra", "da"):
            x = F.max_pool2d(F.pad(x, (0, 1, 0, 0), "constant", 0), 2, stride=(2, 1))
        elif self.view in ("er", "ed"):
            x = F.max_pool2d(F.pad(x, (0, 0, 0, 1), "constant", 0), 2, stride=(1, 2))
        x2 = F.max_pool2d(self.double_conv_block2(x), 2, stride=2)
        return x2, self.single_conv_block1_1x1(x2)


class TMVA4D(nn.Module):
    def __init__(self, variant, width=1.0, classes=2):
        super().__init__()
        f = scaled(128, width)
        hidden = scaled(VARIANTS[variant][2], width) if VARIANTS[variant][2] else 0
        for v in VIEWS:
            setattr(self, f"{v}_encoding_branch", EncodingBranch(variant, v, f, hidden))
        for v in VIEWS:
            setattr(self, f"{v}_aspp_block", ASPPBlock(f, f))
        for v in VIEWS:
            setattr(self, f"{v}_single_conv_block1_1x1", ConvBlock(5 * f, f, 1, 0, 1))
        self.ea_single_conv_block2_1x1 = ConvBlock(5 * f, f, 1, 0, 1)
        self.ea_upconv1 = nn.ConvTranspose2d(6 * f, f, 2, stride=2)
        self.ea_double_conv_block1 = DoubleConvBlock(f, f)
        self.ea_upconv2 = nn.ConvTranspose2d(f, f, 2, stride=2)  # registered, never called
        self.ea_double_conv_block2 = DoubleConvBlock(f, f)
        self.ea_final = nn.Conv2d(f, classes, 1)

    def forward(self, ea, da, ed, er, ra):
        latents, features = [], []
        for v, x in zip(VIEWS, (ea, da, ed, er, ra)):
            x2, x3 = getattr(self, f"{v}_encoding_branch")(x)
            latents.append(x3)
            features.append(getattr(self, f"{v}_single_conv_block1_1x1")(getattr(self, f"{v}_aspp_block")(x2)))
        z = self.ea_single_conv_block2_1x1(torch.cat(latents, 1))
        x = torch.cat((features[0], z, features[1], features[2], features[3], features[4]), 1)
        x = self.ea_double_conv_block2(self.ea_double_conv_block1(self.ea_upconv1(x)))
        return self.ea_final(x)


def randomise(model):
    """Every parameter and buffer random, at scales that keep activations O(1) through the net
    (He-uniform weights; BatchNorm affine and running statistics near 1 and 0, variance
    positive), and peepholes large enough to change the output."""
    with torch.no_grad():
        for name, p in model.named_parameters():
            leaf = name.rsplit(".", 1)[-1]
            if leaf.startswith("W_c"):
                p.uniform_(-0.5, 0.5)
            elif p.dim() > 1:
                # A 2x2 stride-2 transposed convolution feeds each output from one kernel tap.
                transposed = isinstance(model.get_submodule(name.rsplit(".", 1)[0]), nn.ConvTranspose2d)
                fan_in = p.shape[0] if transposed else p[0].numel()
                bound = (6.0 / fan_in) ** 0.5
                p.uniform_(-bound, bound)
            elif leaf == "weight":  # BatchNorm scale
                p.uniform_(0.5, 1.5)
            else:
                p.uniform_(-0.2, 0.2)
        for name, b in model.named_buffers():
            if name.endswith("running_mean"):
                b.uniform_(-0.2, 0.2)
            elif name.endswith("running_var"):
                b.uniform_(0.5, 1.5)
            elif name.endswith("num_batches_tracked"):
                b.fill_(int(torch.randint(1, 100000, ())))


def relocate_to_cuda(path):
    """Rewrites a torch.save zip so its storages say they were saved from "cuda:0"."""
    with zipfile.ZipFile(path) as z:
        records = [(info, z.read(info)) for info in z.infolist()]
    cpu = b"X\x03\x00\x00\x00cpu"  # BINUNICODE "cpu" in the persistent ids of data.pkl
    cuda = b"X\x06\x00\x00\x00cuda:0"
    with zipfile.ZipFile(path, "w", zipfile.ZIP_STORED) as z:
        for info, data in records:
            if info.filename.endswith("data.pkl"):
                assert cpu in data, "no cpu location in " + info.filename
                data = data.replace(cpu, cuda)
            z.writestr(info, data)


def make(out_dir, case):
    fields = case.split(":")
    name, variant, width, batch = fields[0], fields[1], float(fields[2]), int(fields[3])
    flags = set(fields[4:])
    torch.manual_seed(sum(map(ord, name)))
    model = TMVA4D(variant, width)
    randomise(model)
    model.eval()
    frames = VARIANTS[variant][0]
    inputs = {v: torch.rand(batch, 1, frames, *VIEW_SIZE[v]) for v in VIEWS}
    with torch.no_grad():
        output = model(*(inputs[v] for v in VIEWS))
    folder = out_dir + "/" + name
    os.makedirs(folder, exist_ok=True)
    state = model.state_dict()
    if "nested" in flags:
        # Beside the state_dict, entries a training checkpoint carries (a NumPy scalar among them).
        state = {"state_dict": state, "epoch": 3, "best_val_dice": numpy.float64(0.61),
                 "optimizer": {"param_groups": [{"lr": 1e-4, "betas": (0.9, 0.999)}]}}
    torch.save(state, folder + "/state_dict.pt", pickle_protocol=4 if "protocol4" in flags else 2)
    if "cuda" in flags:
        relocate_to_cuda(folder + "/state_dict.pt")
    io = {f"input.{v}": inputs[v] for v in VIEWS}
    io["output"] = output
    torch.save(io, folder + "/io.pt")
    print(f"{name}: {variant} width {width} batch {batch}: output std {output.std():.3f}, "
          f"max |output| {output.abs().max():.3f}")


def compare(expected_path, actual_path):
    expected = torch.load(expected_path, map_location="cpu")
    expected = expected.get("state_dict", expected)
    actual = torch.load(actual_path)
    if set(expected) != set(actual):
        print("names differ: missing", sorted(set(expected) - set(actual))[:3],
              "extra", sorted(set(actual) - set(expected))[:3])
        return 1
    for key, tensor in expected.items():
        if actual[key].dtype != tensor.dtype or not torch.equal(actual[key], tensor):
            print("tensor", key, "differs:", actual[key].dtype, "vs", tensor.dtype)
            return 1
    print(f"{len(expected)} tensors identical")
    return 0


def main(argv):
    torch.set_num_threads(2)
    if len(argv) >= 3 and argv[0] == "make":
        for case in argv[2:]:
            make(argv[1], case)
        return 0
    if len(argv) == 3 and argv[0] == "compare":
        return compare(argv[1], argv[2])
    print(__doc__, file=sys.stderr)
    return 2


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
