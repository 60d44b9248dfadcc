// SPDX-License-Identifier: MIT
// The ship-in-level-ice study on the CUDA backend: the same source as main.cpp, compiled by nvcc.
#include "main.cpp"
