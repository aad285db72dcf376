#pragma once
// Precompiled header for every translation unit that uses LibTorch (see CMakeLists.txt):
// <torch/torch.h> alone costs ~15 s of compile time per file on this machine.
#include <torch/torch.h>
