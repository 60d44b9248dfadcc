// SPDX-License-Identifier: MIT
// The ship-in-level-ice example on the CUDA backend: the same source as main.cpp, compiled by nvcc.
#include "main.cpp"
