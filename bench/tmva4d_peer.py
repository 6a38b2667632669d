"""The PyTorch-eager peer of bench/tmva4d_bench.cpp: TMVA4D-CNN-5 as the tests' PyTorch reference
defines it from shared/spec/tmva4d.md (tests/infer/model/tmva4d_reference.py), with the
benchmark's weights and inputs, run the way PyTorch users run inference: model.eval() under
torch.no_grad(), default memory format, the public code's in-place LeakyReLUs.

It is driven over stdin/stdout so that the C++ benchmark can interleave its own frames with this
process's (the machine is shared and noisy; alternating lets both see the same load):
  ready                              printed once the network is loaded and warmed up
  stdin "time N"       -> stdout "ms <t1> ... <tN>"   N timed forwards
  stdin "output PATH"  -> stdout "saved"              the logits, raw float32 in C order
  stdin "quit" or end of input                        exits

    /usr/bin/python3 bench/tmva4d_peer.py --width 1 --threads 2 --warmup 1 \\
        --state-dict STATE_DICT.pt --inputs INPUTS.pt     (INPUTS.pt: {"ea": (1, 1, 5, 128, 128), ...})
"""

import argparse
import os
import sys
import time

import torch
import torch.nn as nn

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), os.pardir, "tests", "infer", "model"))
from tmva4d_reference import TMVA4D, VIEWS  # noqa: E402


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--width", type=float, default=1.0)
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("--warmup", type=int, default=1)
    parser.add_argument("--state-dict", required=True)
    parser.add_argument("--inputs", required=True)
    args = parser.parse_args()
    torch.set_num_threads(args.threads)
    net = TMVA4D("tmva4d-cnn-5", args.width)
    for module in net.modules():  # as the public code builds them: LeakyReLU(inplace=True)
        if isinstance(module, nn.LeakyReLU):
            module.inplace = True
    net.load_state_dict(torch.load(args.state_dict))
    net.eval()
    views = torch.load(args.inputs)
    inputs = [views[v] for v in VIEWS]
    with torch.no_grad():
        for _ in range(args.warmup):
            net(*inputs)
        print("ready", flush=True)
        for line in sys.stdin:
            words = line.split()
            if not words or words[0] == "quit":
                break
            if words[0] == "output":
                net(*inputs).contiguous().numpy().tofile(words[1])
                print("saved", flush=True)
                continue
            times_ms = []
            for _ in range(int(words[1])):
                start = time.perf_counter()
                net(*inputs)
                times_ms.append((time.perf_counter() - start) * 1e3)
            print("ms " + " ".join(f"{t:.3f}" for t in times_ms), flush=True)


if __name__ == "__main__":
    main()
